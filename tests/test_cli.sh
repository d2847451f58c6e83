#!/bin/sh
# Tests of the `opshock` command as a user runs it.
# Usage: test_cli.sh OPSHOCK CASE WORK_DIR   (CASE: one of the names below)
#        test_cli.sh --list                  (the case names, one a line)
# tests/CMakeLists.txt registers each listed case as the CTest test cli_CASE, so a new case
# needs no CMake edit: a case is a label of the `case` below, two spaces in, alone on its line
# ("  name)"); a case whose name ends in -mpi runs only when opshock is built with MPI.
set -u
if [ "${1:-}" = "--list" ]; then
  sed -n 's/^  \([a-z0-9][a-z0-9-]*\))$/\1/p' "$0"
  exit 0
fi
opshock=$1
case_name=$2
work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1  # each case from an empty folder

fail() {
  echo "FAIL ($case_name): $*" >&2
  exit 1
}

# expect_status STATUS COMMAND...: runs COMMAND (stdout to out.txt, stderr to err.txt).
expect_status() {
  want=$1
  shift
  "$@" > out.txt 2> err.txt
  got=$?
  [ "$got" -eq "$want" ] || { cat err.txt >&2; fail "'$*' exited with $got, expected $want"; }
}

# wait_for_rows FILE ROWS PID: waits until FILE has at least ROWS lines; after 60 s kills PID
# and fails.
wait_for_rows() {
  tries=0
  until [ -f "$1" ] && [ "$(wc -l < "$1")" -ge "$2" ]; do
    tries=$((tries + 1))
    [ "$tries" -lt 600 ] || { kill -KILL "$3"; fail "no $2 rows in $1 after 60 s"; }
    sleep 0.1
  done
}

expect_in() {  # expect_in FILE TEXT: fixed TEXT occurs in FILE
  grep -qF -- "$2" "$1" || { cat "$1" >&2; fail "$1 does not contain: $2"; }
}

case $case_name in
  help)
    expect_status 0 "$opshock" --help
    expect_in out.txt print-default
    expect_in out.txt check-config
    expect_status 0 "$opshock" check-config --help
    expect_in out.txt --set
    ;;
  default-via-file)
    "$opshock" print-default > default.toml || fail "print-default failed"
    expect_status 0 "$opshock" check-config default.toml
    # The effective configuration is the default itself, after check-config's header line.
    tail -n +2 out.txt | cmp -s - default.toml || fail "check-config default.toml differs from print-default"
    ;;
  default-via-stdin)
    "$opshock" print-default | "$opshock" check-config - > out.txt 2> err.txt ||
      { cat err.txt >&2; fail "print-default | check-config - failed"; }
    expect_in out.txt "[operating]"
    ;;
  set-overrides)
    expect_status 0 "$opshock" check-config --set operating.rpm=5400 --set shock.shape=haversine
    expect_in out.txt "rpm = 5400.0"
    expect_in out.txt 'shape = "haversine"'
    ;;
  bad-key)
    expect_status 2 "$opshock" check-config --set operating.rmp=5400
    expect_in err.txt "operating.rmp"
    expect_in err.txt "did you mean operating.rpm?"
    printf '[operating]\nrmp = 5400\n' > bad_key.toml
    expect_status 2 "$opshock" check-config bad_key.toml
    expect_in err.txt "bad_key.toml:2:1: unknown key operating.rmp"
    ;;
  bad-value)
    printf '[disk]\nthickness_m = -1.0\n' > bad_value.toml
    expect_status 2 "$opshock" check-config bad_value.toml
    expect_in err.txt "bad_value.toml:2:15: disk.thickness_m = -1 is out of range"
    ;;
  bad-usage)
    expect_status 2 "$opshock" check-config --no-such-option
    expect_status 2 "$opshock"
    expect_status 2 "$opshock" check-config no-such-file.toml
    expect_in err.txt "no-such-file.toml"
    ;;
  rail-file)
    # The default slider as a CML Air rail.dat flies exactly as the default configuration:
    # the same steady.json apart from its point of interest (the trailing-edge centre, whose
    # gap is the nominal fly height).
    examples=$(cd "$(dirname "$0")/../tools/examples" && pwd) || fail "no tools/examples"
    expect_status 0 "$opshock" fly --set grid.nx=32 --set grid.ny=28 --out toml --quiet
    expect_status 0 "$opshock" fly --set grid.nx=32 --set grid.ny=28 --out rail --quiet \
        --set slider.rail_file="$examples/femto_rail.dat"
    # steady.json without its points_of_interest (written with an indent of 2).
    without_points() {
      awk '/^  "points_of_interest": \[\],?$/ {next}
           /^  "points_of_interest": \[$/ {skip=1; next}
           skip && /^  \],?$/ {skip=0; next}
           !skip' "$1"
    }
    expect_in toml/steady.json '"points_of_interest": [],'
    without_points toml/steady.json > toml.json
    without_points rail/steady.json > rail.json
    cmp -s toml.json rail.json || { diff toml.json rail.json >&2; fail "the rail file flies differently"; }
    nominal=$(sed -n 's/^  "nominal_fly_height_nm": \(.*\),$/\1/p' rail/steady.json)
    [ -n "$nominal" ] || fail "no nominal_fly_height_nm"
    [ "$(grep -c '"gap_nm"' rail/steady.json)" -eq 1 ] || fail "rail.dat has one point of interest"
    expect_in rail/steady.json "\"gap_nm\": $nominal,"
    # import-rail prints the design as TOML, which is the same configuration.
    expect_status 0 "$opshock" import-rail "$examples/femto_rail.dat"
    cp out.txt imported.toml
    expect_in imported.toml "[slider]"
    expect_in imported.toml "[[slider.layers]]"
    expect_status 0 "$opshock" check-config imported.toml
    tail -n +2 out.txt > imported_effective.toml
    expect_status 0 "$opshock" check-config --set slider.rail_file="$examples/femto_rail.dat"
    tail -n +2 out.txt | sed '/^rail_file = /d; /^# The slider below was read from /d' > rail_effective.toml
    sed '/^rail_file = /d' imported_effective.toml | cmp -s - rail_effective.toml ||
        fail "import-rail's TOML and the rail file give different configurations"
    # The effective configuration of a rail file holds the design itself and reads back.
    expect_in rail_effective.toml "[[slider.layers]]"
    expect_status 0 "$opshock" check-config --set slider.rail_file="$examples/femto_rail.dat"
    tail -n +2 out.txt > written.toml
    expect_status 0 "$opshock" check-config written.toml
    # A configuration that sets both is refused, naming both.
    printf '[slider]\nrail_file = "%s"\nlength_m = 1e-3\n' "$examples/femto_rail.dat" > both.toml
    expect_status 2 "$opshock" check-config both.toml
    expect_in err.txt "both.toml:3:12: slider.length_m is set, and so is slider.rail_file"
    # A bad file: its name, line and what is wrong.
    head -n 12 "$examples/femto_rail.dat" > truncated.dat
    expect_status 2 "$opshock" import-rail truncated.dat
    expect_in err.txt "truncated.dat:"
    expect_status 2 "$opshock" fly --set slider.rail_file=truncated.dat --out bad --quiet
    expect_in err.txt "truncated.dat:"
    # The example with a ramp, sloped walls and a taper flies; its two points of interest are
    # reported.
    expect_status 0 "$opshock" fly --set grid.nx=32 --set grid.ny=28 --out walled --quiet \
        --set slider.rail_file="$examples/walled_rail.dat"
    [ "$(grep -c '"gap_nm"' walled/steady.json)" -eq 2 ] || fail "walled_rail.dat: two points"
    expect_in walled/steady.json "        0.0008,"
    # A wall wider than the corners of its edge allow is bad input, found before any solve.
    cat > wide.toml <<'TOML'
[slider]
[[slider.walls]]
distances_m = [0.0, 0.2e-3]
depths_m = [0.0, 2.3e-6]
[[slider.layers]]
depth_m = 2.3e-6
polygons = [[[0, 0], [0.85e-3, 0], [0.85e-3, 0.7e-3], [0, 0.7e-3]]]
[[slider.layers]]
depth_m = 0.0
polygons = [[[0.3e-3, 0.2e-3], [0.6e-3, 0.2e-3], [0.6e-3, 0.45e-3], [0.5e-3, 0.45e-3],
             [0.5e-3, 0.3e-3], [0.4e-3, 0.3e-3], [0.4e-3, 0.45e-3], [0.3e-3, 0.45e-3]]]
walls = [[0, 0, 0, 0, 1, 0, 0, 0]]
TOML
    expect_status 2 "$opshock" check-config wide.toml
    expect_in err.txt "slider.layers: layer 2, polygon 1"
    expect_in err.txt "more than the corners of that edge allow"
    ;;
  fly)
    # The flying attitude on a coarse grid: results, fields and a table.
    expect_status 0 "$opshock" fly --set grid.nx=32 --set grid.ny=28 --out flyout --quiet
    expect_in out.txt "nominal fly height"
    for key in nominal_fly_height_nm min_fly_height_nm pitch_urad roll_urad air_bearing_force_N \
               positive_force_N negative_force_N pitch_moment_Nm roll_moment_Nm stiffness \
               newton_iterations '"converged": true' '"nx": 32'; do
      expect_in flyout/steady.json "$key"
    done
    expect_in flyout/pressure.csv "x_m,y_m,pressure_Pa,gauge_pressure_Pa"
    expect_in flyout/gap.csv "x_m,y_m,recess_depth_m,gap_nm"
    [ "$(wc -l < flyout/pressure.csv)" -eq $((32 * 28 + 1)) ] || fail "pressure.csv rows"
    expect_in flyout/config.toml "nx = 32"
    ;;
  run)
    # A short shock run on a coarse grid: history, summary, exit status; --shock-g overrides.
    expect_status 0 "$opshock" run --shock-g -150 --set grid.nx=24 --set grid.ny=20 \
        --set shock.duration_s=0.2e-3 --out runout --quiet
    expect_in out.txt "opshock run: -150.0 G, completed"
    expect_in runout/history.csv "time_s,shock_acceleration_G,slider_z_m,slider_pitch_rad,slider_roll_rad,disk_z_m,disk_pitch_rad,disk_roll_rad,relative_z_m,relative_pitch_rad,relative_roll_rad,nominal_fly_height_m,min_fly_height_m,air_bearing_force_N,positive_force_N,negative_force_N,contact_force_N,impact_force_N,max_contact_pressure_Pa,contact_area_m2,max_penetration_m,penetration_x_m,penetration_y_m,dimple_force_N,dimple_separation_m,step_s,newton_iterations"
    for key in '"shock_g": -150' max_nominal_fly_height_nm min_nominal_fly_height_nm \
               min_fly_height_nm max_air_bearing_force_N min_air_bearing_force_N \
               max_contact_force_N max_impact_force_N max_contact_pressure_Pa \
               max_contact_area_m2 max_penetration_nm '"max_penetration_time_s": null' \
               '"air_bearing_broke": false' \
               '"first_contact_time_s": null' '"first_impact_time_s": null' '"steps"' \
               rejected_steps newton_iterations factorizations wall_time_s '"completed": true'; do
      expect_in runout/summary.json "$key"
    done
    [ "$(wc -l < runout/history.csv)" -gt 10 ] || fail "history.csv has too few rows"
    # The energy balance's columns end the row; its summary keys.
    expect_in runout/history.csv "newton_iterations,energy_kinetic_J,energy_strain_J,work_shock_J,work_air_bearing_J,work_contact_J,work_suspension_contacts_J,dissipated_damping_J,energy_residual_J,energy_residual_bound_J"
    # Then the real surface's gaps and the contact's work by parts.
    expect_in runout/history.csv "energy_residual_bound_J,min_fly_height_x_m,min_fly_height_y_m,nominal_surface_gap_m,min_node_gap_m,work_contact_asperity_J,work_contact_elastic_J,work_contact_plastic_J,work_contact_damping_J,work_contact_remainder_J,contact_elastic_energy_J,contact_plastic_energy_J"
    for key in energy_residual_max_relative energy_residual_bound_relative \
               '"energy_largest_term": "work_shock_J"'; do
      expect_in runout/summary.json "$key"
    done
    expect_in runout/summary.json '"first_dimple_separation_time_s": null'
    # A limiter's columns, summary keys and plot.
    printf '[[suspension.limiters]]\nname = "tongue"\nx_m = -0.4e-3\ny_m = 0.0\n' > limiter.toml
    printf 'clearance_m = 50e-6\nstiffness_N_per_m = 1e5\n' >> limiter.toml
    expect_status 0 "$opshock" run limiter.toml --shock-g 300 --set grid.nx=24 --set grid.ny=20 \
        --set shock.duration_s=0.1e-3 --out limout --quiet
    expect_in limout/history.csv "dimple_force_N,dimple_separation_m,limiter_tongue_force_N,limiter_tongue_gap_m,step_s"
    expect_in limout/summary.json '"first_limiter_contact_time_s": null'
    expect_in limout/summary.json '"max_limiter_force_N"'
    if command -v gnuplot > /dev/null; then
      [ -s limout/limiters.png ] || fail "a run with a limiter has no limiters.png"
      [ -s limout/dimple.png ] || fail "a run has no dimple.png"
    fi
    expect_in runout/config.toml "amplitude_G = -150"
    # Every plot is drawn, also the log-scale contact plot of a run without contact.
    if command -v gnuplot > /dev/null; then
      expect_in runout/summary.json '"warnings": []'
      [ -s runout/contact.png ] || fail "a run without contact has no contact.png"
    fi
    # Without --quiet a progress line goes to standard error.
    expect_status 0 "$opshock" run --set grid.nx=24 --set grid.ny=20 --set shock.duration_s=0.05e-3 --out runout2 \
        --set 'slider.points_of_interest_m=[[0.85e-3, 0.35e-3], [0.8e-3, 0.3e-3]]'
    expect_in err.txt "ETA"
    # Points of interest: a gap column each after the nominal fly height; the first is the
    # nominal point itself.
    expect_in runout2/history.csv "nominal_fly_height_m,poi1_gap_m,poi2_gap_m,min_fly_height_m"
    awk -F, 'NR > 1 && $12 != $13 { bad = 1 } NR > 1 && $14 == $12 { same = 1 }
             END { exit bad || same }' runout2/history.csv ||
        fail "poi1_gap_m is not the nominal fly height, or poi2_gap_m is"
    expect_status 2 "$opshock" run --shock-g 2e5 --out runbad --quiet
    expect_in err.txt "shock.amplitude_G"
    ;;
  run-impacts-long)
    # +600 G to just past the first slap (0.5853 ms): impacts.csv and summary.json's `impacts`
    # agree, one row per impact; each onset comes before its first row of impact force, and the
    # slap's (the largest force's) within 5 % of its duration: the integrator lands on the real
    # surface's touch, and the contact's patches, sampling that surface on elements, see it a
    # few nanometres deeper, three small steps later (docs/outputs.md). A run of about 20 s of
    # CPU: long.
    expect_status 0 "$opshock" run --shock-g 600 --set shock.duration_s=0.59e-3 --out imp --quiet
    expect_in out.txt "  impacts  "
    expect_in imp/impacts.csv "start_time_s,peak_time_s,end_time_s,ongoing,peak_force_N,impulse_N_s,impulse_error_N_s,max_pressure_Pa,max_penetration_m,x_m,y_m,energy_dissipated_J,landed_on_onset"
    python3 - imp/summary.json imp/impacts.csv imp/history.csv <<'PY' ||
import csv, json, math, sys
summary = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
history = list(csv.DictReader(open(sys.argv[3])))
impacts = summary["impacts"]
assert len(impacts) == len(rows) >= 2, (len(impacts), len(rows))
for i, r in zip(impacts, rows):
    for key, value in r.items():
        want = i[key]
        if isinstance(want, bool):
            assert float(value) == float(want), (key, value, want)
        elif want is None:
            assert math.isnan(float(value)), (key, value)
        else:
            assert math.isclose(float(value), want, rel_tol=1e-12, abs_tol=0.0), (key, value, want)
t = [float(h["time_s"]) for h in history]
f = [float(h["impact_force_N"]) for h in history]
for n, i in enumerate(impacts):
    if i["peak_force_N"] == 0.0:
        continue
    k = next(k for k in range(len(t)) if t[k] >= i["start_time_s"] and f[k] > 0.0)
    assert i["start_time_s"] <= t[k], (n, i["start_time_s"], t[k])
slap = max(impacts, key=lambda i: i["peak_force_N"])
assert slap["peak_force_N"] > 0.1 and slap["landed_on_onset"], slap
k = next(k for k in range(len(t)) if t[k] >= slap["start_time_s"] and f[k] > 0.0)
duration = slap["end_time_s"] - slap["start_time_s"]
assert 0.0 <= t[k] - slap["start_time_s"] <= 0.05 * duration, (slap, t[k - 3:k + 1])
assert slap["start_time_s"] < slap["peak_time_s"] < slap["end_time_s"], slap
assert slap["impulse_N_s"] > 0.0 and slap["energy_dissipated_J"] > 0.0, slap
assert summary["event_landings"] >= 1, summary["event_landings"]
PY
        fail "impacts.csv and summary.json's impacts disagree, or an onset is off its rows"
    ;;
  run-interrupt)
    # A run stopped by SIGINT (at about 10 %), SIGTERM (about 50 %) or SIGKILL keeps what it
    # computed: history.csv up to its last step, every row whole; after SIGINT/SIGTERM a
    # summary with completed false and interrupted true, exit 128 + the signal's number, the
    # results moved into place (no work folder or lock left); after SIGKILL they stay in the
    # work folder DIR.partial.
    columns=47  # 27, the energy balance's 9, the real surface's gaps' 4, the contact work's 7
    for plan in INT:60:130 TERM:300:143 KILL:150:137; do
      sig=${plan%%:*}; rest=${plan#*:}; rows=${rest%%:*}; want=${rest#*:}
      "$opshock" run --set grid.nx=40 --set grid.ny=36 --out "run$sig" --quiet \
          > out.txt 2> err.txt &
      pid=$!
      wait_for_rows "run$sig.partial/history.csv" "$rows" "$pid"
      kill -"$sig" "$pid"
      wait "$pid"
      got=$?
      [ "$got" -eq "$want" ] || { cat err.txt >&2; fail "SIG$sig: exit $got, expected $want"; }
      results="run$sig"
      [ "$sig" != KILL ] || results="run$sig.partial"
      n=$(wc -l < "$results/history.csv")
      [ "$n" -ge "$rows" ] || fail "SIG$sig: history.csv lost rows ($n)"
      [ "$n" -lt 700 ] || fail "SIG$sig: the run was not stopped early ($n rows)"
      awk -F, -v c="$columns" 'NF != c { bad = 1 } END { exit bad }' "$results/history.csv" ||
          fail "SIG$sig: a row of history.csv is not whole"
      [ "$(tail -c 1 "$results/history.csv" | od -An -c | tr -d ' ')" = '\n' ] ||
          fail "SIG$sig: history.csv does not end with a whole line"
      if [ "$sig" != KILL ]; then
        [ ! -e "run$sig.partial" ] && [ ! -e "run$sig.lock" ] ||
            fail "SIG$sig: the work folder or the lock was left: $(ls -d run$sig.*)"
        expect_in "run$sig/summary.json" '"completed": false'
        expect_in "run$sig/summary.json" '"interrupted": true'
        expect_in "run$sig/summary.json" "interrupted by SIG$sig"
        expect_in err.txt "interrupted by SIG$sig"
      fi
    done
    ;;
  plot-failure)
    # Plots are a view of the results: a failing gnuplot leaves the results, warnings (stderr
    # and summary.json) and no PNG, exit 0; a run that computes nothing says why, with nulls.
    mkdir -p fakebin
    printf '#!/bin/sh\necho "gnuplot: broken on purpose" >&2\nexit 1\n' > fakebin/gnuplot
    chmod +x fakebin/gnuplot
    expect_status 0 env PATH="$PWD/fakebin:$PATH" "$opshock" run --set grid.nx=24 \
        --set grid.ny=20 --set shock.duration_s=0.05e-3 --out broken
    expect_in err.txt "opshock run: warning: fly_height.png: gnuplot failed"
    expect_in broken/summary.json '"completed": true'
    expect_in broken/summary.json 'broken on purpose'
    [ -z "$(ls broken/*.png 2> /dev/null)" ] || fail "a failed plot left a PNG"
    expect_status 0 env PATH="$PWD/fakebin:$PATH" "$opshock" structure --duration-s 5e-3 \
        --out broken-structure --quiet
    expect_in broken-structure/structure.json od_peak_difference_percent
    expect_status 1 "$opshock" run --set solver.newton_max_iterations=1 --set grid.nx=24 \
        --set grid.ny=20 --out nosteps
    expect_in err.txt "the steady flying attitude did not converge"
    grep -q gnuplot err.txt && fail "a plot message hides the cause"
    expect_in nosteps/summary.json '"max_nominal_fly_height_nm": null'
    expect_in nosteps/summary.json '"completed": false'
    [ -z "$(ls nosteps/*.png 2> /dev/null)" ] || fail "a run with no steps left a PNG"
    ;;
  referenced-files)
    # Files a configuration refers to are input too: read and checked by check-config (and
    # before any computation by every command), bad ones are exit 2 naming key, line, column.
    printf 'time_s,acceleration_G\n0,0\n1e-4,nan\n2e-4,0\n' > nan.csv
    printf 'time_s,acceleration_G\n0,0\n1e-4,1e7\n2e-4,0\n' > huge.csv
    printf 'time_s,acceleration_G\n5e-3,0\n6e-3,100\n7e-3,0\n' > late.csv
    printf 'time_s,acceleration_G\n0,0\n1e-4,100\n2e-4,0\n' > ok.csv
    printf 'frequency_Hz,damping\n1,2\n' > modes.csv
    tab="--set shock.shape=tabulated --set shock.table_file"
    expect_status 2 "$opshock" check-config $tab=nan.csv
    expect_in err.txt "shock.table_file"
    expect_in err.txt "row 3, column 2"
    expect_status 2 "$opshock" check-config $tab=huge.csv
    expect_in err.txt "outside the accelerations allowed for shock.amplitude_G"
    expect_status 2 "$opshock" check-config $tab=late.csv
    expect_in err.txt "the run would see no shock"
    expect_status 2 "$opshock" check-config --set suspension.modal_file=modes.csv
    expect_in err.txt "suspension.modal_file"
    expect_in err.txt "line 1 (header)"
    expect_status 2 "$opshock" modes --set suspension.modal_file=modes.csv --out m
    expect_status 2 "$opshock" check-config --set slider.thickness_m=2e-6
    expect_in err.txt 'layer 1 ("cavity"): depth_m = 2.3e-06 must be less than slider.thickness_m'
    expect_status 0 "$opshock" check-config $tab=ok.csv
    expect_status 2 "$opshock" run $tab=ok.csv --shock-g 300 --out tab --quiet
    expect_in err.txt "scale the table's accelerations instead"
    expect_status 2 "$opshock" sweep $tab=ok.csv --g 100,200 --out tabsweep
    expect_in err.txt "tabulated pulse"
    expect_status 2 "$opshock" run --shock-g '' --out empty --quiet
    expect_in err.txt "no shock level"
    ;;
  input-limits)
    # Input files are read with a size limit (core/input_file.hpp): /dev/zero, an endless
    # standard input or a file larger than the limit is bad input naming the file and limit.
    expect_status 2 "$opshock" check-config /dev/zero
    expect_in err.txt "/dev/zero: larger than 1 MiB, the limit of a configuration file"
    head -c 1048577 /dev/zero | "$opshock" check-config - > out.txt 2> err.txt
    [ $? -eq 2 ] || { cat err.txt >&2; fail "check-config - of 1 MiB + 1 byte did not exit 2"; }
    expect_in err.txt "<stdin>: larger than 1 MiB"
    printf 'time_s,acceleration_G\n0,0\n1e-4,100\n2e-4,0\n' > big.csv
    truncate -s 65M big.csv || fail "truncate failed"
    expect_status 2 "$opshock" check-config --set shock.shape=tabulated \
        --set shock.table_file=big.csv
    expect_in err.txt "shock.table_file: shock table"
    expect_in err.txt "big.csv\": larger than 64 MiB, the limit of a shock table"
    expect_status 2 "$opshock" check-config --set suspension.modal_file=big.csv
    expect_in err.txt "suspension.modal_file: "
    expect_in err.txt "big.csv: larger than 64 MiB, the limit of a suspension modal file"
    expect_status 2 "$opshock" fit --modes big.csv --out limitfit
    expect_in err.txt "big.csv: larger than 64 MiB, the limit of a measured-modes file"
    rm -f big.csv
    ;;
  write-errors)
    # A write that fails is a failure naming what it could not write, never a silent exit 0;
    # an --out that cannot be written is bad input.
    "$opshock" print-default > /dev/full 2> err.txt && fail "print-default > /dev/full exited 0"
    expect_in err.txt "cannot write standard output"
    "$opshock" check-config > /dev/full 2> err.txt && fail "check-config > /dev/full exited 0"
    expect_in err.txt "cannot write standard output"
    expect_status 2 "$opshock" fly --out /dev/null/results
    expect_in err.txt "--out /dev/null/results"
    ;;
  results-folder)
    # A results folder holds one command's files or another's, never a mix; one process at a
    # time writes it; a folder opshock did not write is never replaced; a killed command's
    # work folder is kept and named.
    tiny="--set grid.nx=24 --set grid.ny=20 --set shock.duration_s=0.3e-3"
    expect_status 0 "$opshock" modes --out same
    [ -f same/modes.json ] && [ -f same/.opshock-results ] || fail "modes wrote no results"
    expect_status 0 "$opshock" fly --set grid.nx=24 --set grid.ny=20 --out same --quiet
    [ -f same/steady.json ] || fail "fly wrote no steady.json"
    [ ! -e same/modes.json ] || fail "the earlier command's modes.json stayed beside fly's results"
    [ ! -e same.partial ] && [ ! -e same.lock ] || fail "a work folder or lock was left"
    # A second run killed early into a folder with complete results: the earlier results stay
    # whole (their summary, their config), the killed run's rows are in the work folder, and
    # the next command is refused until that folder is moved away.
    expect_status 0 "$opshock" run $tiny --out r --quiet
    cp r/summary.json first-summary.json
    "$opshock" run --set grid.nx=40 --set grid.ny=36 --set shock.amplitude_G=300 --out r \
        --quiet > out.txt 2> err.txt &
    pid=$!
    wait_for_rows "r.partial/history.csv" 20 "$pid"
    # Meanwhile a second process on the same folder is refused at once.
    expect_status 2 "$opshock" run $tiny --out r --quiet
    expect_in err.txt "another opshock process (pid $pid) is writing this results folder"
    kill -KILL "$pid"
    wait "$pid"
    cmp -s r/summary.json first-summary.json || fail "the earlier summary.json changed"
    expect_in r/config.toml "nx = 24"
    expect_in r.partial/config.toml "nx = 40"
    expect_status 2 "$opshock" run $tiny --out r --quiet
    expect_in err.txt "'r.partial' holds the results of an earlier opshock command"
    rm -rf r.partial
    expect_status 0 "$opshock" run $tiny --out r --quiet
    # A folder with files opshock did not write is refused and left as it was.
    mkdir mine && echo "my notes" > mine/notes.txt
    expect_status 2 "$opshock" modes --out mine
    expect_in err.txt "the folder holds files opshock did not write"
    expect_in mine/notes.txt "my notes"
    [ ! -e mine.partial ] && [ ! -e mine.lock ] || fail "a refused command left a work folder or lock"
    # An empty folder is taken; a plain file is not.
    mkdir empty
    expect_status 0 "$opshock" modes --out empty
    echo x > plain
    expect_status 2 "$opshock" modes --out plain
    expect_in err.txt "exists and is not a folder"
    # A smaller sweep into an earlier sweep's folder keeps none of its levels.
    expect_status 0 "$opshock" sweep $tiny --g 0,100 --out sw --quiet
    [ -d sw/g+100 ] || fail "no level folder g+100"
    expect_status 0 "$opshock" sweep $tiny --g 0 --out sw --quiet
    [ ! -e sw/g+100 ] || fail "the earlier sweep's level g+100 stayed beside the new sweep.csv"
    [ "$(ls -d sw/g* | tr '\n' ' ')" = "sw/g+0 " ] || fail "sweep folder holds $(ls sw)"
    expect_in sw/g+0/run.log "opshock run"
    # A failed command (here: a write over a file-size limit) never replaces earlier results:
    # its files go to DIR.failed.
    expect_status 0 "$opshock" run $tiny --out kept --quiet
    cp kept/summary.json kept-summary.json
    (trap '' XFSZ; ulimit -f 64; "$opshock" run --set grid.nx=48 --set grid.ny=40 --out kept \
        --quiet) > out.txt 2> err.txt && fail "a run over the file-size limit exited 0"
    expect_in err.txt "the files written before the error are in 'kept.failed' ('kept' keeps the earlier results)"
    cmp -s kept/summary.json kept-summary.json || fail "the failed run changed the earlier results"
    [ -f kept.failed/history.csv ] || fail "the failed run's history is not in kept.failed"
    # Not inside another results folder, not the current folder, not a foreign lock file.
    expect_status 2 "$opshock" modes --out kept/inner
    expect_in err.txt "lies inside the results folder"
    (cd kept && "$opshock" modes --out . > ../out.txt 2> ../err.txt); got=$?
    [ "$got" -eq 2 ] || fail "--out . inside a results folder: exit $got"
    expect_in err.txt "is the current folder or holds it"
    mkdir data && echo mine > data/mine.txt && echo "my notes" > notes.lock
    mkdir notes
    expect_status 2 "$opshock" modes --out notes
    expect_in err.txt "'notes.lock' exists and is not an opshock lock file"
    expect_in notes.lock "my notes"
    ln -s notes.lock link.lock
    expect_status 2 "$opshock" modes --out link
    expect_in notes.lock "my notes"
    # A symbolic link to a folder stands for that folder.
    mkdir -p scratch/target && ln -s scratch/target linked
    expect_status 0 "$opshock" modes --out linked
    [ -L linked ] && [ -f scratch/target/modes.json ] || fail "the link was replaced, or its folder not written"
    # A work folder with nothing computed in it (a command stopped before it computed) does not
    # block the next command.
    mkdir stopped.partial && touch stopped.partial/.opshock-results stopped.partial/config.toml
    expect_status 0 "$opshock" modes --out stopped
    ;;
  out-reserved)
    # DIR.partial, DIR.failed and DIR.lock of a results folder are never an --out, nor anything
    # inside them: a second command can neither mix its files into a running command's work
    # folder nor wipe a killed command's kept one.
    tiny="--set grid.nx=24 --set grid.ny=20 --set shock.duration_s=0.1e-3"
    for name in X.partial X.failed X.lock; do
      expect_status 2 "$opshock" modes --out "$name"
      expect_in err.txt "--out $name: a name ending in .${name#X.} is what opshock gives"
      [ ! -e "$name" ] || fail "a refused --out $name was created"
    done
    "$opshock" run --set grid.nx=40 --set grid.ny=36 --out R --quiet > run.txt 2>&1 &
    pid=$!
    wait_for_rows "R.partial/history.csv" 5 "$pid"
    expect_status 2 "$opshock" run $tiny --out R.partial --quiet
    expect_status 2 "$opshock" run $tiny --out R.partial/inner --quiet
    expect_in err.txt "lies inside"
    kill -KILL "$pid"
    wait "$pid"
    expect_in R.partial/config.toml "nx = 40"
    [ ! -e R.partial/inner ] && [ ! -e R.partial/history.csv.partial ] || fail "a run nested in R.partial"
    rows=$(wc -l < R.partial/history.csv)
    expect_status 2 "$opshock" run $tiny --out R.partial --quiet
    [ "$(wc -l < R.partial/history.csv)" -eq "$rows" ] || fail "the kept R.partial was replaced"
    # A running study's work folder: no run by hand inside it.
    mkdir -p S.partial && touch S.partial/.opshock-results
    expect_status 2 "$opshock" run $tiny --out S.partial/point --quiet
    expect_in err.txt "lies inside"
    ;;
  stdout-failure)
    # A command whose report on standard output cannot be written (a full disk, a closed
    # stdout) fails without replacing earlier results: its files go to DIR.failed.
    tiny="--set grid.nx=24 --set grid.ny=20 --set shock.duration_s=0.1e-3"
    expect_status 0 "$opshock" run $tiny --out R --quiet
    cp R/summary.json first.json
    "$opshock" run $tiny --set shock.amplitude_G=300 --out R --quiet > /dev/full 2> err.txt &&
        fail "a run with stdout on /dev/full exited 0"
    expect_in err.txt "cannot write standard output"
    cmp -s R/summary.json first.json || fail "a failed report replaced the earlier results"
    expect_in R.failed/config.toml "amplitude_G = 300"
    rm -rf R.failed
    "$opshock" run $tiny --set shock.amplitude_G=300 --out R --quiet >&- 2> err.txt &&
        fail "a run with stdout closed exited 0"
    cmp -s R/summary.json first.json || fail "a run with stdout closed replaced the earlier results"
    [ -f R.failed/history.csv ] || fail "no R.failed after a run with stdout closed"
    expect_status 0 "$opshock" modes --out M
    "$opshock" modes --set operating.rpm=5400 --out M > /dev/full 2> err.txt &&
        fail "modes > /dev/full exited 0"
    [ -f M.failed/modes.json ] && ! grep -q "rpm = 5400" M/config.toml ||
        fail "modes > /dev/full replaced the earlier results"
    ;;
  stdin-unreadable)
    # A configuration on standard input that cannot be read is bad input, never the default
    # case.
    mkdir somedir
    "$opshock" run - --out R --quiet <&- > out.txt 2> err.txt; got=$?
    [ "$got" -eq 2 ] || fail "run - with stdin closed: exit $got"
    expect_in err.txt "<stdin>: the configuration on standard input ('-') cannot be read"
    "$opshock" run - --out R --quiet < somedir > out.txt 2> err.txt; got=$?
    [ "$got" -eq 2 ] || fail "run - < a folder: exit $got"
    expect_in err.txt "cannot be read (Is a directory)"
    "$opshock" check-config - < somedir > out.txt 2> err.txt; got=$?
    [ "$got" -eq 2 ] || fail "check-config - < a folder: exit $got"
    [ ! -e R ] && [ ! -e R.partial ] || fail "an unreadable case left results"
    ;;
  input-paths)
    # Every input path that cannot be opened is bad input naming the key, the path and why.
    ln -s loop1 loop2 && ln -s loop2 loop1 && mkdir folder
    examples=$(cd "$(dirname "$0")/../tools/examples" && pwd) || fail "no tools/examples"
    why="a loop of symbolic links"
    expect_status 2 "$opshock" check-config loop1
    expect_in err.txt "loop1: cannot read the configuration file ($why"
    expect_status 2 "$opshock" check-config --set slider.rail_file=loop1
    expect_in err.txt "slider.rail_file: $PWD/loop1: cannot read the rail file ($why"
    expect_status 2 "$opshock" check-config --set shock.shape=tabulated --set shock.table_file=loop1
    expect_in err.txt "shock.table_file = \"$PWD/loop1\": $why"
    expect_status 2 "$opshock" check-config --set suspension.modal_file=loop1
    expect_in err.txt "suspension.modal_file: $PWD/loop1: cannot read the suspension modal file ($why"
    expect_status 2 "$opshock" fit --modes loop1 --out f
    expect_in err.txt "--modes: loop1: cannot read the measured-modes file ($why"
    expect_status 2 "$opshock" check-config --set slider.rail_file=folder
    expect_in err.txt "cannot read the rail file (a folder, not a file)"
    expect_status 2 "$opshock" check-config folder
    expect_in err.txt "folder: cannot read the configuration file (a folder, not a file)"
    expect_status 2 "$opshock" check-config --set suspension.modal_file=folder
    expect_in err.txt "(a folder, not a file)"
    expect_status 2 "$opshock" check-config --set slider.rail_file=missing.dat
    expect_in err.txt "missing.dat: cannot read the rail file (no such file)"
    ;;
  out-holds-input)
    # An --out that holds a file the case reads is refused: replacing it would delete the input.
    tiny="--set grid.nx=24 --set grid.ny=20 --set shock.duration_s=0.1e-3"
    expect_status 0 "$opshock" run $tiny --out R --quiet
    printf 'time_s,acceleration_G\n0,0\n1e-5,100\n2e-5,0\n' > R/table.csv
    expect_status 2 "$opshock" run $tiny --set shock.shape=tabulated --set shock.table_file=R/table.csv \
        --out R --quiet
    expect_in err.txt "holds shock.table_file"
    [ -f R/table.csv ] || fail "the input table was deleted"
    expect_status 2 "$opshock" run R/config.toml --out R --quiet
    expect_in err.txt "holds the configuration file"
    expect_status 2 "$opshock" sweep R/config.toml --g 0 --out R --quiet
    expect_in err.txt "holds the configuration file"
    ;;
  limiter-contact)
    # A limiter lies over the slider; a stiff one carries no force apart, and its force, its
    # first contact time and its gap agree.
    lim='[[suspension.limiters]]\nname = "t"\n'
    printf "${lim}x_m = -9.9e-3\ny_m = 0.0\nclearance_m = 1e-9\nstiffness_N_per_m = 1e10\n" > far.toml
    expect_status 2 "$opshock" check-config far.toml
    expect_in err.txt 'limiter 1 ("t"): x_m = -0.0099, y_m = 0 lies off the slider'
    printf "${lim}x_m = 9e-3\ny_m = 9e-3\nclearance_m = 1e-9\nstiffness_N_per_m = 1e10\n" > far2.toml
    expect_status 2 "$opshock" check-config far2.toml
    expect_in err.txt "lies off the slider"
    printf "${lim}x_m = 0.0\ny_m = 0.0\nclearance_m = 1e-9\nstiffness_N_per_m = 1e10\n" > stiff.toml
    expect_status 0 "$opshock" run stiff.toml --shock-g 600 --set grid.nx=24 --set grid.ny=20 \
        --set shock.duration_s=0.4e-3 --out L --quiet
    # Columns limiter_t_force_N and limiter_t_gap_m: a force above the smoothing's 69 uN only
    # with the gap closed (restitution 1: no dashpot), and a contact time exactly when one is.
    awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) { if ($i == "limiter_t_force_N") f = i; if ($i == "limiter_t_gap_m") g = i } }
             NR > 1 && $f > 7e-5 { touched = 1; if ($g > 0) bad = 1 }
             END { if (bad) exit 1; if (touched) exit 2 }' L/history.csv; touched=$?
    [ "$touched" -ne 1 ] || fail "a limiter force above 69 uN with its gap open"
    if [ "$touched" -eq 2 ]; then
      grep -q '"first_limiter_contact_time_s": null' L/summary.json &&
          fail "the limiter carried force, and first_limiter_contact_time_s is null"
    else
      expect_in L/summary.json '"first_limiter_contact_time_s": null'
    fi
    ;;
  signals)
    # SIGHUP, SIGUSR1 and SIGPIPE stop a run as SIGTERM does; a second stop signal ends it at
    # once with a message; a work folder with nothing computed does not block the next run.
    for plan in HUP:129 USR1:138 PIPE:141; do
      sig=${plan%%:*}; want=${plan#*:}
      "$opshock" run --set grid.nx=40 --set grid.ny=36 --out "r$sig" --quiet > out.txt 2> err.txt &
      pid=$!
      wait_for_rows "r$sig.partial/history.csv" 5 "$pid"
      kill -"$sig" "$pid"
      wait "$pid"
      got=$?
      [ "$got" -eq "$want" ] || { cat err.txt >&2; fail "SIG$sig: exit $got, expected $want"; }
      [ ! -e "r$sig.partial" ] && [ ! -e "r$sig.lock" ] || fail "SIG$sig left a work folder or lock"
      expect_in "r$sig/summary.json" "interrupted by SIG$sig"
    done
    # Two signals at once (held while stopped): the first stops the run, the second ends it.
    "$opshock" run --set grid.nx=40 --set grid.ny=36 --out two --quiet > out.txt 2> err.txt &
    pid=$!
    wait_for_rows "two.partial/history.csv" 5 "$pid"
    kill -STOP "$pid" && kill -INT "$pid" && kill -TERM "$pid" && kill -CONT "$pid"
    wait "$pid"
    got=$?
    # The kernel delivers the held signals in its own order: the second one's status.
    [ "$got" -eq 143 ] || [ "$got" -eq 130 ] ||
        { cat err.txt >&2; fail "a second stop signal: exit $got, expected 130 or 143"; }
    expect_in err.txt "a second stop signal: ending at once"
    expect_in err.txt "move or remove that folder"
    expect_status 2 "$opshock" run --set grid.nx=24 --set grid.ny=20 --out two --quiet
    expect_in err.txt "'two.partial' holds the results of an earlier opshock command"
    expect_in err.txt "look at them, then move that folder away or remove it"
    # Killed before its first step: config.toml and a history.csv of its header alone.
    mkdir early.partial && touch early.partial/.opshock-results early.partial/config.toml
    echo "time_s,shock_acceleration_G" > early.partial/history.csv
    expect_status 0 "$opshock" modes --out early
    ;;
  read-only-folder)
    # A results folder the user made read-only (mode 555) is refused before anything is
    # computed, and keeps its results. The superuser may write anything: as root the commands
    # run as the user nobody (setpriv), or the case is skipped.
    as_user=""
    if [ "$(id -u)" -eq 0 ]; then
      command -v setpriv > /dev/null || { echo "read-only-folder: root without setpriv: skipped"; exit 0; }
      as_user="setpriv --reuid=65534 --regid=65534 --clear-groups"
      chmod 777 . && $as_user test -w . ||
          { echo "read-only-folder: nobody cannot write here: skipped"; exit 0; }
    fi
    expect_status 0 $as_user "$opshock" modes --out RO
    chmod 555 RO
    expect_status 2 $as_user "$opshock" modes --set operating.rpm=5400 --out RO
    expect_in err.txt "'RO' is not writable"
    [ ! -e RO.partial ] || fail "a read-only folder left RO.partial"
    grep -q "rpm = 5400" RO/config.toml && fail "the read-only folder was replaced"
    [ -f RO/modes.json ] || fail "the read-only folder lost its results"
    chmod 755 RO
    ;;
  physical-scales)
    # Values far below any physical scale (subnormal, or under a key's floor) are refused by
    # validation, not left to fail the computation.
    for key in shock.width_s shock.duration_s contact.summit_height_std_m operating.rpm \
               air.viscosity_Pa_s slider.length_m disk.thickness_m solver.min_step_s; do
      expect_status 2 "$opshock" check-config --set "$key=5e-324"
      expect_in err.txt "$key = 5e-324"
    done
    expect_in err.txt "a subnormal number"
    expect_status 2 "$opshock" check-config --set shock.width_s=1e-9
    expect_in err.txt "allowed: a finite number in [1e-06, 1]"
    # Tiny but normal values that failed the computation (exit 1): a non-finite residual, a
    # failed eigen solve.
    for kv in air.ambient_pressure_Pa=1e-300 slider.density_kg_per_m3=1e-300 \
              disk.density_kg_per_m3=1e-300; do
      expect_status 2 "$opshock" fly --set grid.nx=16 --set grid.ny=16 --set "$kv" --out f --quiet
      expect_in err.txt "is out of range"
    done
    ;;
  study-point-checks)
    # Every point of a study goes through the checks of check-config with its --set.
    examples=$(cd "$(dirname "$0")/../tools/examples" && pwd) || fail "no tools/examples"
    expect_status 2 "$opshock" check-config --set slider.rail_file="$examples/femto_rail.dat" \
        --set slider.crown_m=1e-9
    expect_status 2 "$opshock" study --set grid.nx=24 --set grid.ny=20 \
        --set slider.rail_file="$examples/femto_rail.dat" --vary slider.crown_m=1e-9,2e-9 --out st
    expect_in err.txt "point crown_m+1e-09: --set slider.crown_m=1e-09: slider.crown_m is set, and so is slider.rail_file"
    [ ! -e st ] && [ ! -e st.partial ] || fail "a refused study left a folder"
    # The same with the case on standard input: read once, each point checked against it.
    printf '[slider]
rail_file = "%s"
' "$examples/femto_rail.dat" > rail.toml
    "$opshock" study - --set grid.nx=24 --set grid.ny=20 --vary slider.crown_m=1e-9,2e-9         --out st < rail.toml > out.txt 2> err.txt; got=$?
    [ "$got" -eq 2 ] || { cat err.txt >&2; fail "study - with rail_file and --vary crown: exit $got"; }
    expect_in err.txt "slider.crown_m is set, and so is slider.rail_file"
    ;;
  out-rules-every-command)
    # The results-folder rules hold for every subcommand with --out, and for a point run of a
    # sweep or a study: a reserved name, a folder inside another results folder or inside a
    # work folder, and an --out holding the configuration file are refused with exit 2, and
    # nothing is created.
    examples=$(cd "$(dirname "$0")/../tools/examples" && pwd) || fail "no tools/examples"
    tiny="--set grid.nx=24 --set grid.ny=20 --set shock.duration_s=0.1e-3"
    expect_status 0 "$opshock" modes --out kept
    "$opshock" print-default > kept/case.toml
    mkdir -p work.partial && touch work.partial/.opshock-results
    for command in fly modes structure fit run sweep study; do
      case $command in
        fit) args="--modes $examples/suspension_modes_1inch.csv" ;;
        sweep) args="--g 0" ;;
        study) args="--vary shock.amplitude_G=0,100" ;;
        *) args="" ;;
      esac
      for out in new.partial new.failed new.lock kept/inner work.partial/inner; do
        expect_status 2 "$opshock" $command $args $tiny --out "$out" --quiet
        [ ! -e "$out" ] || fail "$command --out $out was created"
      done
      expect_status 2 "$opshock" $command kept/case.toml $args $tiny --out kept --quiet
      expect_in err.txt "holds the configuration file"
      [ -f kept/case.toml ] || fail "$command deleted its configuration file"
    done
    # A point run of a sweep writes inside the sweep's work folder, and a run by hand there is
    # refused: the rules hold for the points too (each point's folder a results folder).
    expect_status 0 "$opshock" sweep $tiny --g 0 --out sw --quiet
    [ -f sw/g+0/.opshock-results ] && [ -f sw/g+0/summary.json ] || fail "the sweep's point has no results folder"
    expect_status 0 "$opshock" study $tiny --vary shock.amplitude_G=0 --out st --quiet
    [ -f st/amplitude_G+0/.opshock-results ] || fail "the study's point has no results folder"
    expect_status 2 "$opshock" run $tiny --out sw/g+0 --quiet
    expect_in err.txt "lies inside the results folder"
    ;;
  full-disk)
    # Results onto a nearly full file system (a small tmpfs if this process may mount one,
    # else a file-size limit): every command either succeeds with whole files, or exits
    # non-zero naming the file it could not write; never a 0-byte or cut file with exit 0.
    mkdir -p disk
    if mount -t tmpfs -o size=4m tmpfs disk 2> /dev/null; then
      limit=mount
      trap 'umount disk 2> /dev/null' EXIT
    else
      limit=ulimit
      echo "full-disk: cannot mount a tmpfs here; limiting the file size instead"
    fi
    check_results() {  # check_results STATUS DIR: whole files or a named failure
      if [ "$1" -eq 0 ]; then
        for png in $(find "$2" -name '*.png'); do
          [ "$(tail -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = "49454e44ae426082" ] ||
              fail "$png is not a whole PNG although the command exited 0"
        done
        [ -z "$(find "$2" -type f -size 0)" ] || fail "empty files with exit 0: $(find "$2" -size 0)"
        for json in $(find "$2" -name '*.json'); do
          tail -c 2 "$json" | grep -q '}' || fail "$json is cut although the command exited 0"
        done
      else
        grep -q "cannot write\|no space\|No space\|too large" err.txt ||
            { cat err.txt >&2; fail "exit $1 without naming what could not be written"; }
      fi
    }
    for kb in 8 40 80 160 400; do
      if [ "$limit" = mount ]; then
        rm -rf disk/* disk/.[!.]* 2> /dev/null
        head -c $((4096 - kb))k /dev/zero > disk/filler 2> /dev/null
        "$opshock" fly --set grid.nx=32 --set grid.ny=28 --out disk/fly --quiet > out.txt 2> err.txt
        got=$?
      else
        rm -rf disk/fly disk/fly.partial
        (trap '' XFSZ; ulimit -f $((kb * 2)); "$opshock" fly --set grid.nx=32 --set grid.ny=28 \
            --out disk/fly --quiet) > out.txt 2> err.txt
        got=$?
      fi
      echo "fly with $kb KiB free: exit $got"
      [ "$got" -le 2 ] || { cat err.txt >&2; fail "fly with $kb KiB free: exit $got"; }
      results=disk/fly
      [ -d "$results" ] || results=disk/fly.partial
      [ ! -d "$results" ] || check_results "$got" "$results"
      [ "$got" -ne 0 ] || [ "$(wc -l < disk/fly/pressure.csv)" -eq $((32 * 28 + 1)) ] ||
          fail "pressure.csv is cut although fly exited 0"
    done
    [ "$limit" != mount ] || { umount disk; trap - EXIT; }
    ;;
  memory-limit)
    # A grid whose factorization would not fit is refused before anything of its size is built
    # (exit 2, naming the estimate, the limit and a grid that fits); the limit can be set.
    expect_status 2 "$opshock" check-config --set grid.nx=4096 --set grid.ny=4096
    expect_in err.txt "grid.nx = 4096, grid.ny = 4096: the LU factorization of the 16777216-unknown system needs about"
    expect_in err.txt "a grid that fits: --set grid.nx="
    OPSHOCK_MEMORY_LIMIT_MB=5 expect_status 2 "$opshock" fly --out small --quiet
    expect_in err.txt "more than the 5 MiB opshock may use (OPSHOCK_MEMORY_LIMIT_MB)"
    [ ! -e small ] && [ ! -e small.partial ] || fail "a refused run left a results folder"
    # The grid it proposes fits.
    grid=$(sed -n 's/.*a grid that fits: \(.*\)$/\1/p' err.txt)
    OPSHOCK_MEMORY_LIMIT_MB=5 expect_status 0 "$opshock" check-config $grid
    OPSHOCK_MEMORY_LIMIT_MB=lots expect_status 2 "$opshock" check-config
    expect_in err.txt "OPSHOCK_MEMORY_LIMIT_MB = 'lots' is not a number of MiB of at least 1"
    for bad in 0 0.5 ' 5' '5 ' 0x10 inf nan ''; do
      OPSHOCK_MEMORY_LIMIT_MB=$bad expect_status 2 "$opshock" check-config
    done
    # No grid of the shape fits: said so, not a grid below the smallest allowed.
    OPSHOCK_MEMORY_LIMIT_MB=1 expect_status 2 "$opshock" check-config --set grid.nx=4096 --set grid.ny=8
    expect_in err.txt "no grid of this shape with at least 8 cells a side fits"
    # A sweep runs no more levels at a time than fit in memory together.
    OPSHOCK_MEMORY_LIMIT_MB=40 expect_status 0 "$opshock" sweep --set grid.nx=128 --set grid.ny=112 \
        --set shock.duration_s=0.05e-3 --g 0,100,200 --jobs 3 --out sw
    expect_in err.txt "opshock sweep: 2 levels at a time, not 3"
    ;;
  dense-table)
    # A 200 000-row table of the default half-sine runs like the analytic pulse (its rows are
    # not step boundaries): the same steps and the same fly heights to 1e-6 nm.
    awk 'BEGIN { print "time_s,acceleration_G"; n = 200000
                 for (i = 0; i < n; i++) { t = 0.5e-3 * i / (n - 1)
                   printf "%.12e,%.12e\n", t, 200 * sin(3.141592653589793 * t / 0.5e-3) } }' \
        > dense.csv
    small="--set grid.nx=32 --set grid.ny=28 --set shock.duration_s=1e-3 --quiet"
    expect_status 0 "$opshock" run $small --set 'shock.shape="tabulated"' \
        --set "shock.table_file=\"$PWD/dense.csv\"" --out table
    expect_status 0 "$opshock" run $small --out analytic
    steps() { sed -n 's/.*"steps": \([0-9]*\).*/\1/p' "$1/summary.json"; }
    [ "$(steps table)" -eq "$(steps analytic)" ] ||
        fail "the dense table took $(steps table) steps, the analytic pulse $(steps analytic)"
    fh() { sed -n "s/.*\"$2\": \([-0-9.e+]*\).*/\1/p" "$1/summary.json"; }
    for key in max_nominal_fly_height_nm min_nominal_fly_height_nm min_fly_height_nm; do
      awk -v a="$(fh table $key)" -v b="$(fh analytic $key)" \
          'BEGIN { d = a - b; exit !(d < 1e-6 && d > -1e-6) }' ||
          fail "$key: $(fh table $key) with the table, $(fh analytic $key) analytic"
    done
    ;;
  sweep-interrupt)
    # SIGTERM to a sweep reaches its running levels, which stop after their current step and
    # keep their results; no level starts after it, no process is left, exit 143.
    "$opshock" sweep --set grid.nx=40 --set grid.ny=36 --g 100,200,300,400 --jobs 2 \
        --out sw --quiet > out.txt 2> err.txt &
    pid=$!
    tries=0
    until [ -f sw.partial/g+100.partial/history.csv ] &&
          [ -f sw.partial/g+200.partial/history.csv ] &&
          [ "$(wc -l < sw.partial/g+100.partial/history.csv)" -ge 30 ] &&
          [ "$(wc -l < sw.partial/g+200.partial/history.csv)" -ge 30 ]; do
      tries=$((tries + 1))
      [ "$tries" -lt 600 ] || { kill -KILL "$pid"; fail "the levels did not start in 60 s"; }
      sleep 0.1
    done
    kill -TERM "$pid"
    wait "$pid"
    got=$?
    [ "$got" -eq 143 ] || { cat err.txt >&2; fail "the sweep exited $got, expected 143"; }
    expect_in err.txt "interrupted by SIGTERM"
    for level in g+100 g+200; do
      expect_in sw/$level/summary.json '"interrupted": true'
    done
    [ ! -e sw/g+300 ] && [ ! -e sw/g+300.log ] || fail "a level started after the signal"
    [ ! -e sw.partial ] || fail "the sweep's work folder was left"
    for cmdline in /proc/[0-9]*/cmdline; do  # no procps needed
      if (tr '\0' ' ' < "$cmdline") 2> /dev/null | grep -qF -- "$PWD/sw"; then
        fail "a level run is still running: $( (tr '\0' ' ' < "$cmdline") 2> /dev/null)"
      fi
    done
    ;;
  fly-fixed)
    expect_status 0 "$opshock" fly --fixed 10,150,0 --set grid.nx=32 --set grid.ny=28 --out fixed --quiet
    expect_in fixed/steady.json '"mode": "fixed"'
    expect_in fixed/steady.json '"pitch_urad": 150'
    expect_status 2 "$opshock" fly --fixed 10,150 --out fixed
    ;;
  modes)
    expect_status 0 "$opshock" modes --out modesout
    expect_in out.txt "first bending"
    for key in '"disk"' '"suspension"' '"frequency_spinning_Hz"' '"forward_Hz"' '"backward_Hz"' \
               '"character": "first torsion"' '"damping_ratio"'; do
      expect_in modesout/modes.json "$key"
    done
    ;;
  modes-export)
    # modes' suspension_modes.csv is the modal file of the same suspension: a run that imports
    # it gives the built-in model's history bit for bit (one modal path, numbers that round-trip).
    expect_status 0 "$opshock" modes --out m --quiet
    expect_in m/suspension_modes.csv "frequency_Hz,damping_ratio,dimple_z,slider_z,slider_pitch,slider_roll,participation_z"
    coarse="--set grid.nx=32 --set grid.ny=28 --set shock.duration_s=4e-4"
    # shellcheck disable=SC2086
    expect_status 0 "$opshock" run $coarse --out built-in --quiet
    # shellcheck disable=SC2086
    expect_status 0 "$opshock" run $coarse --set suspension.modal_file=m/suspension_modes.csv \
        --out imported --quiet
    cmp built-in/history.csv imported/history.csv ||
      fail "the run with modes' exported modal file differs from the built-in model's"
    expect_status 0 "$opshock" modes --set suspension.modal_file=m/suspension_modes.csv --out m2
    expect_in out.txt "imported from "
    expect_in out.txt "m/suspension_modes.csv)"
    ;;
  structure)
    expect_status 0 "$opshock" structure --shock-g 200 --duration-s 5e-3 --out st --quiet
    expect_in st/disk_od.csv "time_s,shock_acceleration_G,od_spinning_m,od_rest_m"
    expect_in st/disk_plane.csv "time_s,z_m,pitch_rad,roll_rad"
    expect_in st/slider.csv "time_s,z_m,pitch_rad,roll_rad"
    expect_in st/slider_spectrum.csv "frequency_Hz,z_m_amplitude"
    expect_in st/structure.json "od_peak_difference_percent"
    expect_in st/config.toml "amplitude_G = 200"
    ;;
  fit)
    # The shipped 1-inch reference modes: fitted exactly; fitted.toml is a valid, runnable case.
    examples=$(cd "$(dirname "$0")/../tools/examples" && pwd) || fail "no tools/examples"
    expect_status 0 "$opshock" fit --modes "$examples/suspension_modes_1inch.csv" --out fitout --quiet
    expect_in out.txt "Ipopt SUCCESS"
    expect_in out.txt "first torsion (character)"
    expect_in out.txt "not fitted: suspension.dimple_stiffness_N_per_m"
    for key in '"ipopt_status": "SUCCESS"' '"converged": true' '"fitted_Hz"' '"error_percent"' \
               '"initial_Hz"' '"mac": null' '"at_bound": "no"' '"iterations"' '"not_fitted"'; do
      expect_in fitout/fit_report.json "$key"
    done
    expect_status 0 "$opshock" check-config fitout/fitted.toml
    expect_in out.txt "hinge_torsion_stiffness_Nm_per_rad = 5.3866"
    # Named parameters (names or config keys) with regularization.
    expect_status 0 "$opshock" fit --modes "$examples/suspension_modes_1inch.csv" --quiet \
      --params suspension.hinge_stiffness_Nm_per_rad,roll_stiffness_Nm_per_rad \
      --regularization 1e-3 --out fit2
    expect_in fit2/fit_report.json '"config_key": "suspension.roll_stiffness_Nm_per_rad"'
    ;;
  fit-bad-file)
    # Bad measured files and options: status 2 and a message naming the line and column.
    printf 'frequency_Hz,weight\n300,1\n300,2\n' > dup.csv
    expect_status 2 "$opshock" fit --modes dup.csv --out badfit
    expect_in err.txt 'dup.csv: line 3, column "frequency_Hz": 300 Hz duplicates line 2'
    printf 'frequency_Hz\n300\nnan\n' > nan.csv
    expect_status 2 "$opshock" fit --modes nan.csv --out badfit
    expect_in err.txt 'nan.csv: line 3, column "frequency_Hz": "nan" is not a finite number'
    printf '# nothing measured\nfrequency_Hz,character\n' > empty.csv
    expect_status 2 "$opshock" fit --modes empty.csv --out badfit
    expect_in err.txt 'empty.csv: no modes'
    printf 'frequency_Hz\n300\n' > one.csv
    expect_status 2 "$opshock" fit --modes one.csv --out badfit \
      --params hinge_stiffness_Nm_per_rad,load_beam_bending_stiffness_Nm2
    expect_in err.txt '2 parameters to fit but one.csv gives only 1 measured frequencies'
    expect_status 2 "$opshock" fit --modes no-such-file.csv --out badfit
    expect_in err.txt '--modes: no-such-file.csv: cannot read the measured-modes file (no such file)'
    expect_status 2 "$opshock" fit --out badfit
    ;;
  run-check-convergence)
    # --check-convergence: the reference run at a tenth of the time tolerances and twice the
    # contact patch's elements in DIR/convergence_reference/, and summary.json's `convergence`
    # holding, for every extremum and event time, both runs' values and their differences.
    small="--set grid.nx=32 --set grid.ny=28 --set shock.duration_s=0.1e-3"
    expect_status 0 "$opshock" run --shock-g 400 $small --check-convergence --out conv --quiet
    expect_in out.txt "Convergence check (--check-convergence):"
    expect_in out.txt "solver.time_rtol: 0.0001 (reference 1e-05)"
    expect_in out.txt "max_air_bearing_force_N"
    expect_in out.txt "first_slap.peak_force_N"
    for f in config.toml history.csv summary.json; do
      [ -s conv/convergence_reference/$f ] || fail "no convergence_reference/$f"
    done
    expect_in conv/convergence_reference/config.toml "patch_elements = 64"
    expect_in conv/convergence_reference/config.toml "time_rtol = 1e-05"
    python3 - conv/summary.json conv/convergence_reference/summary.json <<'PY' ||
import json, sys
run, ref = (json.load(open(p)) for p in sys.argv[1:3])
c = run["convergence"]
assert c["checked"] and c["reference_completed"] and not c["reference_interrupted"], c
assert c["reference_folder"] == "convergence_reference"
t = c["tolerances"]
assert t["run"] == {"solver.time_rtol": 1e-4, "solver.time_atol_m": 1e-11,
                    "solver.time_step_residual_tolerance": 1e-4,
                    "contact.patch_elements": 32}, t["run"]
for key in ("solver.time_rtol", "solver.time_atol_m", "solver.time_step_residual_tolerance"):
    assert t["reference"][key] == t["run"][key] / 10, (key, t["reference"][key])
assert t["reference"]["contact.patch_elements"] == 64
keys = ["steady_nominal_fly_height_nm", "steady_pitch_urad", "max_nominal_fly_height_nm",
        "min_nominal_fly_height_nm", "min_fly_height_nm", "max_air_bearing_force_N",
        "min_air_bearing_force_N", "max_contact_force_N", "max_impact_force_N",
        "max_contact_pressure_Pa", "max_contact_area_m2", "max_penetration_nm",
        "min_dimple_force_N", "max_dimple_separation_m", "max_limiter_force_N",
        "max_penetration_time_s", "break_time_s", "first_contact_time_s", "first_impact_time_s",
        "first_dimple_separation_time_s", "first_limiter_contact_time_s"]
d = c["differences"]
assert sorted(d) == sorted(keys), sorted(set(d) ^ set(keys))
moved = 0
for key in keys:
    a, b = run[key], ref[key]
    assert d[key]["run"] == a and d[key]["reference"] == b, (key, d[key], a, b)
    if a is None or b is None:
        assert d[key]["absolute"] is None and d[key]["relative"] is None, (key, d[key])
        continue
    assert d[key]["absolute"] == a - b, (key, d[key])
    want = (a - b) / abs(b) if b != 0 else (0.0 if a == 0 else None)
    assert d[key]["relative"] == want, (key, d[key], want)
    moved += a != b
assert moved > 0, "the tighter run changed no extremum"
assert run["max_nominal_fly_height_nm"] != ref["max_nominal_fly_height_nm"]
# The impacts' figures: their count, the first impact's and the first slap's, the later
# slaps' envelope; this short run has no impact, so each is null but the count (0 and 0).
figures = ["start_time_s", "peak_force_N", "impulse_N_s", "max_penetration_m",
           "max_pressure_Pa", "energy_dissipated_J"]
envelope = ["later_slaps", "max_peak_force_N", "total_impulse_N_s", "max_penetration_m",
            "max_pressure_Pa", "energy_dissipated_J"]
names = (["impacts"] + ["first_impact." + f for f in figures] +
         ["first_slap." + f for f in figures] + ["later_slaps." + f for f in envelope])
i = c["impacts"]
assert sorted(i) == sorted(names), sorted(set(i) ^ set(names))
assert run["impacts"] == [] and ref["impacts"] == [], (run["impacts"], ref["impacts"])
assert i["impacts"] == {"run": 0, "reference": 0, "absolute": 0, "relative": 0.0}, i["impacts"]
for name in names[1:]:
    assert i[name] == {"run": None, "reference": None, "absolute": None, "relative": None}, name
PY
      fail "convergence differs from the two summaries"
    # A patch that cannot be refined is refused before anything runs.
    expect_status 2 "$opshock" run $small --set contact.patch_elements=64 --check-convergence \
        --out refused --quiet
    expect_in err.txt "contact.patch_elements = 64"
    [ ! -e refused ] || fail "a refused --check-convergence left a results folder"
    # The same for a sweep's levels: each level's run checks its convergence.
    expect_status 0 "$opshock" sweep --set grid.nx=32 --set grid.ny=28 \
        --set shock.duration_s=0.05e-3 --g 200 --check-convergence --out sw --quiet
    expect_in sw/g+200/summary.json '"reference_folder": "convergence_reference"'
    [ -s sw/g+200/convergence_reference/summary.json ] || fail "a sweep level has no reference run"
    expect_in sw/study.json "--check-convergence"
    # SIGTERM while the reference runs: exit 143, the run's results kept and its summary saying
    # the reference was interrupted (no differences), the reference's rows up to there.
    "$opshock" run --set grid.nx=32 --set grid.ny=28 --set shock.duration_s=0.3e-3 \
        --check-convergence --out stopped --quiet \
        > out.txt 2> err.txt &
    pid=$!
    wait_for_rows "stopped.partial/convergence_reference/history.csv" 20 "$pid"
    kill -TERM "$pid"
    wait "$pid"
    got=$?
    [ "$got" -eq 143 ] || { cat err.txt >&2; fail "SIGTERM in the reference: exit $got"; }
    expect_in err.txt "the convergence reference run was interrupted by SIGTERM"
    expect_in stopped/summary.json '"reference_interrupted": true'
    expect_in stopped/summary.json '"differences": null'
    expect_in stopped/summary.json '"completed": true'
    expect_in stopped/convergence_reference/summary.json '"interrupted": true'
    expect_in out.txt "the reference run did not complete: interrupted by SIGTERM"
    # A study point without a finer patch is refused before any point runs.
    expect_status 2 "$opshock" study $small --vary contact.patch_elements=32,64 \
        --check-convergence --out st --quiet
    expect_in err.txt "contact.patch_elements = 64"
    [ ! -e st ] || fail "a refused study left a results folder"
    ;;
  sweep)
    # Three levels on a tiny grid, one and two at a time: each level's run in its folder, one
    # sweep.csv row per level by level, and the same results whatever --jobs (every column but
    # the last, wall_time_s, and each level's history).
    tiny="--set grid.nx=24 --set grid.ny=20 --set shock.duration_s=0.3e-3"
    expect_status 0 "$opshock" sweep $tiny --g -100:100:100 --jobs 1 --out one --quiet
    expect_in out.txt "max nFH"
    expect_status 0 "$opshock" sweep $tiny --g=-100,0,100 --jobs 2 --out two
    expect_in err.txt "3/3 levels done"
    expect_in one/sweep.csv "shock_G,status,max_nominal_fly_height_nm,min_nominal_fly_height_nm,min_fly_height_nm,max_air_bearing_force_N,min_air_bearing_force_N,max_contact_force_N,max_impact_force_N,air_bearing_broke"
    [ "$(cut -d, -f1,2 one/sweep.csv | tr '\n' ' ')" = "shock_G,status -100,ok 0,ok 100,ok " ] ||
      fail "sweep.csv levels and status: $(cut -d, -f1,2 one/sweep.csv | tr '\n' ' ')"
    for level in g-100 g+0 g+100; do
      expect_in one/$level/summary.json '"completed": true'
      expect_in one/$level/run.log "opshock run"
      cmp -s one/$level/history.csv two/$level/history.csv || fail "$level/history.csv differs with --jobs 2"
    done
    expect_in one/g+100/summary.json '"shock_g": 100'
    expect_in one/config.toml "nx = 24"
    sed 's/,[^,]*$//' one/sweep.csv > one.csv
    sed 's/,[^,]*$//' two/sweep.csv > two.csv
    cmp -s one.csv two.csv || { diff one.csv two.csv >&2; fail "sweep.csv differs between --jobs 1 and 2"; }
    if command -v gnuplot > /dev/null 2>&1; then
      for png in max_fly_height_vs_G min_fly_height_vs_G max_air_bearing_force_vs_G \
                 min_air_bearing_force_vs_G contact_force_vs_G; do
        [ -s one/$png.png ] || fail "no $png.png"
      done
    fi
    ;;
  threads)
    # solver.threads: the same history bit for bit at 1 and 2 threads (40 x 32 cells: more
    # than one chunk of cells and of grid rows for each thread), bad counts refused, and a
    # sweep whose points' threads do not fit in the cores refused before it starts.
    small="--set grid.nx=40 --set grid.ny=32 --set shock.duration_s=0.2e-3 --quiet"
    expect_status 0 "$opshock" run $small --set solver.threads=1 --out one
    expect_status 0 "$opshock" run $small --set solver.threads=2 --out two
    cmp -s one/history.csv two/history.csv || fail "history.csv differs between 1 and 2 threads"
    expect_status 2 "$opshock" run --set solver.threads=-1 --out bad
    expect_in err.txt "solver.threads = -1 is out of range; allowed: an integer in [0, 1024]"
    expect_status 2 "$opshock" sweep $small --set solver.threads=1024 --g 0,100 --jobs 2 --out bad
    expect_in err.txt "--jobs 2 with solver.threads = 1024 needs 2048 cores"
    [ ! -e bad/sweep.csv ] || fail "the refused sweep wrote bad/sweep.csv"
    # solver.threads = 0: two levels at a time share the cores (nproc: the affinity's cores).
    per_level=$(( $(nproc) / 2 ))
    [ "$per_level" -ge 1 ] || per_level=1
    expect_status 0 "$opshock" sweep $small --set solver.threads=0 --g 0,100 --jobs 2 --out shared
    expect_in shared/config.toml "threads = 0"
    expect_in shared/g+0/config.toml "threads = $per_level"
    ;;
  sweep-bad-levels)
    # Bad --g or --jobs: status 2, a message saying what is wrong, nothing run.
    expect_status 2 "$opshock" sweep --g 0:100:0 --out bad
    expect_in err.txt "STEP is 0"
    expect_status 2 "$opshock" sweep --g 100:0:10 --out bad
    expect_in err.txt "STEP 10 goes away from STOP 0"
    expect_status 2 "$opshock" sweep --g 0:abc:10 --out bad
    expect_in err.txt 'STOP "abc" is not a finite number'
    expect_status 2 "$opshock" sweep --g 0:100 --out bad
    expect_in err.txt "a range is START:STOP:STEP"
    expect_status 2 "$opshock" sweep --g 0:1e4:1 --out bad
    expect_in err.txt "10001 levels, more than 1000"
    expect_status 2 "$opshock" sweep --g 200,,300 --out bad
    expect_in err.txt 'level "" is not a finite number'
    expect_status 2 "$opshock" sweep --g 200,100,200 --out bad
    expect_in err.txt "level 200 appears twice"
    expect_status 2 "$opshock" sweep --g 0,2e5 --out bad
    expect_in err.txt "shock.amplitude_G"
    expect_status 2 "$opshock" sweep --g 0,100 --jobs 0 --out bad
    expect_status 2 "$opshock" sweep --out bad
    [ ! -e bad ] || fail "a rejected sweep wrote its output folder"
    ;;
  sweep-failed-level)
    # A step-size floor of 10 us that the zero shock never meets but a -1e5 G shock does at once
    # (its first steps fail): that level stops and is reported (CSV status, stderr, exit 1);
    # the other level's row and run stand. (Negative: +1e5 G fails as well, but its Newton
    # iterates go deep into the disk, and the elastic contact solves made that level take 15
    # times as long: 4.8 s against 0.3 s in Release, 80 s under the sanitizers.)
    expect_status 1 "$opshock" sweep --set grid.nx=24 --set grid.ny=20 \
      --set shock.duration_s=0.3e-3 --set solver.min_step_s=1e-5 --set solver.initial_step_s=1e-5 \
      --g 0,-1e5 --jobs 2 --out failed --quiet
    expect_in err.txt "1 of 2 levels did not complete"
    expect_in err.txt "g-100000: stopped: "
    expect_in failed/sweep.csv "0,ok,"
    expect_in failed/sweep.csv "-100000,stopped: "
    [ "$(wc -l < failed/sweep.csv)" -eq 3 ] || fail "sweep.csv rows"
    expect_in failed/g+0/summary.json '"completed": true'
    expect_in failed/g-100000/summary.json '"completed": false'
    log=$(sed -n 's/.*g-100000: stopped: .*(see \(.*\))$/\1/p' err.txt)
    [ -f "$log" ] || fail "the failed level's log '$log' named on stderr does not exist"
    ;;
  study)
    # A 2 x 2 grid of amplitude and width on a tiny grid, two at a time: each point's run in
    # its folder named by its values, with those values; one study.csv row per point in grid
    # order (the first key slowest); the failure map and the two maps for two keys.
    tiny="--set grid.nx=24 --set grid.ny=20 --set shock.duration_s=0.3e-3"
    expect_status 0 "$opshock" study $tiny --vary shock.amplitude_G=-200,200 \
        --vary shock.width_s=0.2e-3:0.4e-3:0.2e-3 --jobs 2 --out two
    expect_in err.txt "4/4 points done"
    expect_in out.txt "flies clear"
    expect_in two/study.csv "shock.amplitude_G,shock.width_s,status,outcome,max_nominal_fly_height_nm,"
    [ "$(cut -d, -f1-4 two/study.csv | tr '\n' ' ')" = "shock.amplitude_G,shock.width_s,status,outcome -200,0.0002,ok,flies clear -200,0.0004,ok,flies clear 200,0.0002,ok,flies clear 200,0.0004,ok,flies clear " ] ||
      fail "study.csv points: $(cut -d, -f1-4 two/study.csv | tr '\n' ' ')"
    for point in amplitude_G-200_width_s+0.0002 amplitude_G+200_width_s+0.0004; do
      expect_in two/$point/summary.json '"completed": true'
      expect_in two/$point/run.log "opshock run"
    done
    expect_in two/amplitude_G+200_width_s+0.0004/config.toml "amplitude_G = 200.0"
    expect_in two/amplitude_G+200_width_s+0.0004/config.toml "width_s = 0.0004"
    expect_in two/amplitude_G-200_width_s+0.0002/config.toml "amplitude_G = -200.0"
    if command -v gnuplot > /dev/null 2>&1; then
      for png in failure_map min_fly_height_map max_impact_force_map; do
        [ -s two/$png.png ] || fail "no $png.png"
      done
    fi
    # One key: plots over it. A Monte-Carlo sample: the same points for the same seed, others
    # for another, each drawn value inside the distribution's interval (short runs: only the
    # points matter here).
    expect_status 0 "$opshock" study $tiny --vary suspension.gram_load_N=0.02,0.03 --out gram --quiet
    tiny="--set grid.nx=24 --set grid.ny=20 --set shock.duration_s=0.05e-3"
    expect_in gram/study.csv "suspension.gram_load_N,status,outcome"
    if command -v gnuplot > /dev/null 2>&1; then [ -s gram/fly_height.png ] || fail "no fly_height.png"; fi
    expect_status 0 "$opshock" study $tiny --vary 'shock.amplitude_G=uniform(100,300)' \
        --vary 'shock.width_s=normal(0.3e-3,0.02e-3)' --samples 3 --seed 7 --out mc1 --quiet
    expect_status 0 "$opshock" study $tiny --vary 'shock.amplitude_G=uniform(100,300)' \
        --vary 'shock.width_s=normal(0.3e-3,0.02e-3)' --samples 3 --seed 7 --out mc2 --quiet
    expect_status 0 "$opshock" study $tiny --vary 'shock.amplitude_G=uniform(100,300)' \
        --vary 'shock.width_s=normal(0.3e-3,0.02e-3)' --samples 3 --seed 8 --out mc3 --quiet
    cut -d, -f1-3 mc1/study.csv > mc1.csv
    cut -d, -f1-3 mc2/study.csv > mc2.csv
    cut -d, -f1-3 mc3/study.csv > mc3.csv
    cmp -s mc1.csv mc2.csv || fail "the same seed drew other points"
    ! cmp -s mc1.csv mc3.csv || fail "another seed drew the same points"
    [ "$(head -1 mc1.csv)" = "sample,shock.amplitude_G,shock.width_s" ] || fail "sample header: $(head -1 mc1.csv)"
    awk -F, 'NR > 1 { if ($2 < 100 || $2 >= 300 || $3 < 0.0002 || $3 > 0.0004) bad = 1; n++ }
             END { exit bad || n != 3 }' mc1.csv || fail "drawn points: $(cat mc1.csv)"
    ls -d mc1/s0001_amplitude_G+* > /dev/null 2>&1 || fail "no sample folder s0001_amplitude_G+...: $(ls mc1)"
    ;;
  study-mpi)
    # A 5 x 2 study of amplitude and width with --jobs 2 and under MPI with 2 and 3 ranks: the
    # same study.csv but for wall_time_s, the same histories, and no point run twice. OpenMPI
    # refuses root unless told (CI runs as root).
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    # Under AddressSanitizer (the sanitizer stage of .ci/run) the ranks run without the leak
    # check: OpenMPI 4.1 keeps about 120 kB at MPI_Finalize, allocated in components it has
    # unloaded by then, so no suppression can name them (a bare MPI_Init/MPI_Finalize program
    # reports the same). The address and undefined-behaviour checks stay on; the local study
    # runs below keep the leak check.
    mpi_asan="ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
    tiny="--set grid.nx=24 --set grid.ny=20 --set shock.duration_s=0.15e-3"
    vary="--vary shock.amplitude_G=-400:400:200 --vary shock.width_s=0.1e-3:0.25e-3:0.15e-3"
    expect_status 0 "$opshock" study $tiny $vary --jobs 2 --out local --quiet
    for ranks in 2 3; do
      expect_status 0 env "$mpi_asan" mpirun -n $ranks --oversubscribe "$opshock" study $tiny $vary \
          --out mpi$ranks
      expect_in err.txt "$ranks MPI ranks with 1 at a time each"
      expect_in err.txt "10/10 points done"
      sed 's/,[^,]*$//' local/study.csv > local.csv
      sed 's/,[^,]*$//' mpi$ranks/study.csv > mpi.csv
      cmp -s local.csv mpi.csv || { diff local.csv mpi.csv >&2; fail "study.csv differs under mpirun -n $ranks"; }
      for point in mpi$ranks/amplitude_G*; do
        [ "$(grep -c "opshock run" "$point/run.log")" -eq 1 ] || fail "$point/run.log: not one run"
        cmp -s "$point/history.csv" "local/${point#mpi$ranks/}/history.csv" ||
          fail "$point/history.csv differs from the local run's"
      done
    done
    ;;
  study-resume)
    # A study killed mid-way (SIGTERM, then SIGKILL): --resume runs only the points without a
    # final result (the ended ones keep their files untouched) and refuses another study's
    # folder.
    small="--set grid.nx=40 --set grid.ny=36 --set shock.duration_s=0.5e-3"
    vary="--vary shock.amplitude_G=100,200,300,400"
    for sig in TERM KILL; do
      rm -rf st st.partial
      "$opshock" study $small $vary --jobs 1 --out st --quiet > out.txt 2> err.txt &
      pid=$!
      tries=0
      until [ -f st.partial/study.csv ] && [ "$(wc -l < st.partial/study.csv)" -ge 2 ] &&
            [ -f st.partial/amplitude_G+200.partial/history.csv ]; do
        tries=$((tries + 1))
        [ "$tries" -lt 600 ] || { kill -KILL "$pid"; fail "the first point did not end in 60 s"; }
        sleep 0.1
      done
      kill -$sig "$pid"
      wait "$pid"
      dir=st.partial
      if [ $sig = TERM ]; then dir=st; fi
      # The killed study's point run stops by itself (it got SIGTERM when its study died).
      tries=0
      while [ -e $dir/amplitude_G+200.lock ]; do
        tries=$((tries + 1))
        [ "$tries" -lt 600 ] || fail "the point run of the killed study did not stop in 60 s"
        sleep 0.1
      done
      [ -d $dir/amplitude_G+100 ] || fail "SIG$sig: no ended point in $dir: $(ls $dir)"
      ended=$(($(wc -l < $dir/study.csv) - 1))
      kept=$(grep -c ',ok,' $dir/study.csv)
      inode=$(ls -i $dir/amplitude_G+100/history.csv | cut -d' ' -f1)
      expect_status 2 "$opshock" study $small --vary shock.amplitude_G=100,200 --jobs 1 --out st --resume
      expect_in err.txt "holds a study of other points"
      expect_status 2 "$opshock" study $small --set operating.rpm=5400 $vary --jobs 1 --out st --resume
      expect_in err.txt "another case than this command's"
      expect_status 0 "$opshock" study $small $vary --jobs 1 --out st --resume
      expect_in err.txt "($kept ended before, $((4 - kept)) to run)"
      [ "$(ls -i st/amplitude_G+100/history.csv | cut -d' ' -f1)" = "$inode" ] ||
        fail "SIG$sig: the ended point amplitude_G+100 was run again"
      [ "$(grep -c ',ok,' st/study.csv)" -eq 4 ] || fail "SIG$sig: after --resume: $(cat st/study.csv)"
      [ "$(grep -c "opshock run" st/amplitude_G+400/run.log)" -eq 1 ] || fail "SIG$sig: point 400's log"
      [ ! -e st.partial ] && [ ! -e st/amplitude_G+200.partial ] || fail "SIG$sig: work folders left"
      [ "$ended" -ge 1 ] || fail "SIG$sig: no ended row before --resume"
    done
    # --resume of a folder that holds no study.
    expect_status 0 "$opshock" modes --out plain-run
    expect_status 2 "$opshock" study $small $vary --out plain-run --resume
    expect_in err.txt "not the folder of an opshock study or sweep"
    [ -d plain-run ] && [ ! -e plain-run.partial ] || fail "a refused --resume moved the folder"
    ;;
  study-bad-specs)
    # Bad --vary, --samples or --seed: status 2, a message naming the spec, nothing run.
    expect_status 2 "$opshock" study --vary shock.amplitud_G=1,2 --out bad
    expect_in err.txt "--vary shock.amplitud_G=1,2: "
    expect_in err.txt "did you mean shock.amplitude_G?"
    expect_status 2 "$opshock" study --vary shock.shape=1,2 --out bad
    expect_in err.txt "--vary shock.shape=1,2: shock.shape is not a number"
    expect_status 2 "$opshock" study --vary shock.amplitude_G=100:0:10 --out bad
    expect_in err.txt "--vary shock.amplitude_G=100:0:10: STEP 10 goes away from STOP 0"
    expect_status 2 "$opshock" study --vary shock.amplitude_G= --out bad
    expect_in err.txt "--vary shock.amplitude_G=: no values given"
    expect_status 2 "$opshock" study --vary 'shock.width_s=normal(1e-3,1e-4)' --out bad
    expect_in err.txt "a distribution needs --samples N"
    expect_status 2 "$opshock" study --vary shock.width_s=1e-3,2e-3 --samples 4 --out bad
    expect_in err.txt "--samples 4: shock.width_s=1e-3,2e-3: with --samples every --vary is a distribution"
    expect_status 2 "$opshock" study --vary 'shock.width_s=normal(1e-3)' --samples 4 --out bad
    expect_in err.txt "normal(...) takes two numbers"
    expect_status 2 "$opshock" study --vary 'shock.width_s=uniform(2e-3,1e-3)' --samples 4 --out bad
    expect_in err.txt "uniform(a,b) needs a < b"
    expect_status 2 "$opshock" study --vary 'shock.width_s=normal(1e-4,1e-3)' --samples 50 --out bad
    expect_in err.txt "is outside shock.width_s's allowed"
    expect_in err.txt "draws are not clamped"
    expect_status 2 "$opshock" study --vary grid.nx=24,24.5 --out bad
    expect_in err.txt "--vary grid.nx=24,24.5: value 24.5 is not an integer"
    expect_status 2 "$opshock" study --vary suspension.gram_load_N=-1,1 --out bad
    expect_in err.txt "value -1 is outside suspension.gram_load_N's allowed"
    expect_status 2 "$opshock" study --vary shock.amplitude_G=1,2 --vary shock.amplitude_G=3 --out bad
    expect_in err.txt "shock.amplitude_G is varied twice"
    expect_status 2 "$opshock" study --vary shock.amplitude_G=0:600:1 --vary shock.width_s=1e-3,2e-3 --out bad
    expect_in err.txt "--vary: 1202 points, more than 1000"
    expect_status 2 "$opshock" study --vary shock.amplitude_G=1,2 --seed 3 --out bad
    expect_in err.txt "--seed is for --samples"
    expect_status 2 "$opshock" study --vary shock.amplitude_G --out bad
    expect_in err.txt "a variation is KEY=SPEC"
    expect_status 2 "$opshock" study --out bad
    [ ! -e bad ] && [ ! -e bad.partial ] || fail "a rejected study wrote its output folder"
    ;;
  version)
    # --version: the version, the commit (or "unknown" outside a git checkout), the build
    # type, the BLAS this process loaded, and whether MPI is in.
    expect_status 0 "$opshock" --version
    expect_in out.txt "opshock 0."
    for key in "commit: " "build type: " "BLAS: " "MPI: "; do expect_in out.txt "$key"; done
    grep -q '^BLAS: .*libblas\|^BLAS: .*openblas' out.txt || fail "no BLAS library named: $(cat out.txt)"
    grep -Eq '^commit: ([0-9a-f]{12}|unknown)$' out.txt || fail "commit line: $(grep commit out.txt)"
    ;;
  progress)
    # Progress where standard error is not a terminal (a file here, as under nohup or a batch
    # job): plain lines, one at every tenth of the simulated time (or 30 s), no carriage
    # return. On a terminal (a pty from script(1)): one line rewritten with carriage returns.
    short="--set grid.nx=24 --set grid.ny=20 --set shock.duration_s=0.3e-3"
    expect_status 0 "$opshock" run $short --out logrun
    cr=$(printf '\r')
    grep -q "$cr" err.txt && fail "a carriage return in the progress of a log: $(od -c err.txt | head)"
    n=$(grep -c '^  t = .* ms of 0.300 ms' err.txt)
    [ "$n" -ge 5 ] && [ "$n" -le 12 ] || { cat err.txt >&2; fail "$n progress lines in the log, expected one a tenth"; }
    expect_in err.txt "100.0%"
    if command -v script > /dev/null 2>&1; then
      script -qec "'$opshock' run $short --out ttyrun" /dev/null > tty.txt 2>&1 ||
          { cat tty.txt >&2; fail "the run on a terminal failed"; }
      grep -q "${cr}  t = " tty.txt || { od -c tty.txt | head -20 >&2; fail "no carriage-return progress on a terminal"; }
      [ "$(grep -c 't = ' tty.txt)" -eq 1 ] || fail "the terminal's progress is not one line"
      expect_in tty.txt "100.0%"
    else
      echo "script(1) not found (Debian: bsdutils): the terminal mode is not tested"
    fi
    ;;
  failure-map-points)
    # A failure map over uneven values marks each point at its own value, not at its tile's
    # centre: the 200 G row's dots sit at 200 (its tile spans -100 .. 350). The gnuplot
    # script is kept by a gnuplot that copies it before drawing.
    command -v gnuplot > /dev/null 2>&1 || { echo "ok ($case_name): no gnuplot, nothing to test"; exit 0; }
    mkdir -p fakebin scripts
    printf '#!/bin/sh\ncp "$1" "%s/scripts/"\nexec %s "$@"\n' "$PWD" "$(command -v gnuplot)" > fakebin/gnuplot
    chmod +x fakebin/gnuplot
    expect_status 0 env PATH="$PWD/fakebin:$PATH" "$opshock" study --set grid.nx=24 --set grid.ny=20 \
        --set shock.duration_s=0.05e-3 --vary shock.amplitude_G=-400,200,500 \
        --vary shock.width_s=0.2e-3,0.3e-3 --jobs 2 --out uneven --quiet
    [ -s uneven/failure_map.png ] || fail "no failure_map.png"
    gp=scripts/failure_map.png.gp
    [ -s "$gp" ] || fail "the failure map's gnuplot script was not kept: $(ls scripts)"
    expect_in "$gp" '$tiles using 6:7 with points'
    awk '/^\$tiles << EOD/ { on = 1; next } /^EOD/ { on = 0 } on && $7 == 200 { rows++
           if ($3 != -100 || $4 != 350) bad = 1 } END { exit bad || rows != 2 }' "$gp" ||
        fail "the 200 G points are not at 200 in tiles -100 .. 350: $(sed -n '/tiles << EOD/,/EOD/p' "$gp")"
    ;;
  configuration-doc)
    # docs/configuration.md is the output of print-default --format markdown (the key
    # registry): the two may not disagree. test_cli.sh is called by its absolute path.
    doc=$(dirname "$0")/../docs/configuration.md
    expect_status 0 "$opshock" print-default --format markdown
    cmp -s out.txt "$doc" || { diff "$doc" out.txt >&2
      fail "docs/configuration.md differs from the schema: regenerate it with 'opshock print-default --format markdown > docs/configuration.md'"; }
    expect_status 2 "$opshock" print-default --format html
    expect_in err.txt "--format"
    ;;
  *)
    fail "unknown case"
    ;;
esac
echo "ok ($case_name)"
