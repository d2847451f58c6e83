#!/bin/sh
# Remakes the pictures of the README and docs/guide.md (docs/figures/guide_*.png), each from
# the command written beside it here and in the guide. Run from the repository's top folder
# after `tools/bootstrap.sh build`; OPSHOCK names another opshock binary. The runs go to a
# temporary folder; only the PNGs are kept. About 10 minutes of CPU time.
# OpenMPI refuses to run as root unless OMPI_ALLOW_RUN_AS_ROOT=1 and
# OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 are set (a container, CI).
# The pictures of docs/validation.md (docs/figures/g+500_*, g+600_*, study_aw_*.png) come from
# `validation`: two runs on the default grid and the amplitude-width study (about 20 minutes
# of CPU time); it runs only when named.
# usage: docs/figures/make.sh [NAME ...]   (names: run fly rail fit sweep study cluster
#                                           validation; all but validation by default)
set -eu
opshock=${OPSHOCK:-$PWD/build/tools/opshock}
figures=$PWD/docs/figures
examples=$PWD/tools/examples
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
keep() {  # keep FILE NAME: copies a made picture into docs/figures as guide_NAME.png
  cp "$1" "$figures/guide_$2.png"
  echo "docs/figures/guide_$2.png"
}
keep_as() {  # keep_as FILE NAME: copies a made picture into docs/figures as NAME.png
  cp "$1" "$figures/$2.png"
  echo "docs/figures/$2.png"
}
coarse="--set grid.nx=32 --set grid.ny=28"  # the study's grid: 16 x fewer cells
names=${*:-run fly rail fit sweep study cluster}
for name in $names; do
  case $name in
    run)  # the default +200 G run on the default grid (the README's picture)
      "$opshock" run --out run --quiet > /dev/null
      keep run/fly_height.png run_fly_height
    fly)  # the steady air bearing of the default slider on the default grid
      "$opshock" fly --out fly > /dev/null
      keep fly/pressure.png fly_pressure ;;
    rail)  # a CML Air rail.dat slider, flown as it is and as TOML
      "$opshock" import-rail "$examples/walled_rail.dat" > slider.toml
      "$opshock" fly slider.toml --out rail > /dev/null
      keep rail/recess.png rail_recess
      keep rail/pressure.png rail_pressure ;;
    fit)  # the suspension fitted to measured modes, then its shock response alone
      "$opshock" fit --modes "$examples/suspension_modes_1inch.csv" --out fit > /dev/null
      "$opshock" structure fit/fitted.toml --out structure --quiet > /dev/null
      keep structure/slider_z.png fit_slider_z ;;
    sweep)  # the run at five shock levels on 64 x 56 cells
      "$opshock" sweep --g -400:400:200 --set grid.nx=64 --set grid.ny=56 --jobs 2 \
          --out sweep --quiet > /dev/null
      keep sweep/min_fly_height_vs_G.png sweep_min_fly_height
    study)  # a failure map over uneven amplitudes and three widths on 32 x 28 cells
      "$opshock" study $coarse --vary shock.amplitude_G=-400,200,500 \
          --vary shock.width_s=0.2e-3,0.5e-3,1e-3 --jobs 2 --out study --quiet > /dev/null
      keep study/failure_map.png study_failure_map
    cluster)  # a study over two MPI ranks (one machine here), one point at a time each
      mpirun -n 2 "$opshock" study $coarse --vary shock.amplitude_G=-300,300 \
          --vary shock.width_s=0.5e-3,1e-3 --out cluster --quiet > /dev/null
      keep cluster/failure_map.png cluster_failure_map ;;
    validation)  # docs/validation.md: single runs at +500 and +600 G, the 5 x 4 study
      "$opshock" run --shock-g 500 --out g500 --quiet > /dev/null
      keep_as g500/fly_height.png g+500_fly_height
      "$opshock" run --shock-g 600 --out g600 --quiet > /dev/null
      keep_as g600/relative_attitude.png g+600_relative_attitude
      "$opshock" study --vary shock.amplitude_G=-800:800:400 \
          --vary shock.width_s=0.2e-3,0.5e-3,1e-3,2e-3 --set grid.nx=64 --set grid.ny=56 \
          --jobs 2 --out study-aw --quiet > /dev/null
      for plot in failure_map min_fly_height_map max_impact_force_map; do
        keep_as "study-aw/$plot.png" "study_aw_$plot"
      done ;;
    *) echo "make.sh: unknown picture $name (run fly rail fit sweep study cluster validation)" >&2
       exit 2 ;;
  esac
done
