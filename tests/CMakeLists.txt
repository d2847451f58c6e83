include(GoogleTest)

# opshock_add_test(NAME SOURCES... [LABELS label...]): one GoogleTest executable, its tests
# registered with CTest. Label "long" marks tests left out of the fast default selection.
# OPSHOCK_EXAMPLES_DIR names the shipped examples (tools/examples) that tests read.
function(opshock_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE opshock::analysis opshock::inverse
                        opshock::build_flags GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
                             OPSHOCK_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/tools/examples")
  set(labels fast)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}"
                       DISCOVERY_TIMEOUT 60)
endfunction()

# The layers of STYLE.md: no include runs upward (core <- models, core <- solvers, both <-
# solvers/analysis, solvers/inverse).
add_test(NAME layers COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layers PROPERTIES LABELS fast)
# The product speaks of itself, not of how its work was organised: no tracked file holds the
# word tests/check_words.sh names.
add_test(NAME words COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_words.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(words PROPERTIES LABELS fast)

opshock_add_test(test_sparse_core SOURCES test_sparse_core.cpp)
# parallel_chunks and solver.threads' resolution (core/parallel_chunks.hpp, thread_count.hpp).
opshock_add_test(test_threads SOURCES test_threads.cpp)
opshock_add_test(test_quadrature SOURCES test_quadrature.cpp)
opshock_add_test(test_linear_solvers SOURCES test_linear_solvers.cpp)
# The command's malloc tuning (tools/heap_reuse.hpp): freed blocks stay in the heap.
opshock_add_test(test_heap_reuse SOURCES test_heap_reuse.cpp)
target_link_libraries(test_heap_reuse PRIVATE opshock::heap_reuse)
opshock_add_test(test_newton SOURCES test_newton.cpp)
opshock_add_test(test_flow_factor SOURCES test_flow_factor.cpp)
# Patir-Cheng flow through the roughness: published fits, the Gaussian mean gap, derivatives.
opshock_add_test(test_roughness_flow SOURCES test_roughness_flow.cpp)
# The clustered, snapped 1-D grid of the tensor grid.
opshock_add_test(test_tensor_grid SOURCES test_tensor_grid.cpp)
opshock_add_test(test_slider_geometry SOURCES test_slider_geometry.cpp)
opshock_add_test(test_reynolds SOURCES test_reynolds.cpp)
# Ramps, a leading-edge taper and sloped walls against the 1-D incompressible slider.
opshock_add_test(test_imported_surfaces SOURCES test_imported_surfaces.cpp)
opshock_add_test(test_config SOURCES test_config.cpp)
# The polygon checks the layers and the rail reader share; the shortest number text; the CSV
# and JSON writers.
opshock_add_test(test_polygon SOURCES test_polygon.cpp)
opshock_add_test(test_number_format SOURCES test_number_format.cpp)
opshock_add_test(test_output SOURCES test_output.cpp)
# Input files read with a size limit: at and over the limit, /dev/zero, a huge sparse file.
opshock_add_test(test_input_file SOURCES test_input_file.cpp)
# The CML Air rail.dat reader: a full design, Fortran's free format, each kind of bad file with
# its line, and the shipped example (tools/examples/femto_rail.dat) as the default slider.
opshock_add_test(test_rail_file SOURCES test_rail_file.cpp)
# The steady flying attitude of the default case; the skew x gram-load sweep and the finest
# grid take minutes and carry the "long" label.
opshock_add_test(test_flying_attitude SOURCES test_flying_attitude.cpp)
opshock_add_test(test_flying_attitude_long SOURCES test_flying_attitude_long.cpp LABELS long)
# Frame beam elements against the cantilever's exact frequencies, the built-in suspension's
# reference modes and characters, dK/dp and eigenvalue sensitivities against finite
# differences, and the imported modal CSV reader.
opshock_add_test(test_suspension SOURCES test_suspension.cpp)
# The spinning disk: annular plate FE against the exact Bessel solution, modes, participation,
# disk plane under the slider.
opshock_add_test(test_disk SOURCES test_disk.cpp)
# Shock pulses, the exact modal (single-DOF) response against closed forms, the shock response
# spectrum's impulsive limit, and the FFTW amplitude spectrum.
opshock_add_test(test_shock_and_modal_response SOURCES test_shock_and_modal_response.cpp)

opshock_add_test(test_modal_structure SOURCES test_modal_structure.cpp)
# The suspension's own contacts: the no-tension dashpot's restitution, the smooth ramp, a lumped
# load beam and slider separating at the dimple against an independent integration.
opshock_add_test(test_suspension_contacts SOURCES test_suspension_contacts.cpp
                 support/structure_contact_system.cpp)
# Head-disk contact: Greenwood-Williamson pressure against an independent quadrature and closed
# forms, slopes and load Jacobians against finite differences, Hunt-Crossley restitution of a
# point mass at several speeds, the impact-speed memory, bad parameters.
opshock_add_test(test_contact SOURCES test_contact.cpp)
# The BDF2 integrator on ODEs with known solutions: its order, the trapezoidal blend, the error
# estimate and control, the stop request, the variable-step coefficients.
opshock_add_test(test_bdf2_integrator SOURCES test_bdf2_integrator.cpp)
opshock_add_test(test_bdf2_events SOURCES test_bdf2_events.cpp)
opshock_add_test(test_slider_drop_events SOURCES test_slider_drop_events.cpp)
opshock_add_test(test_impacts SOURCES test_impacts.cpp)
# The operational-shock run: the whole step Jacobian against finite differences, the rest
# state, BDF2's order on a moderate shock, zero shock on the default case.
opshock_add_test(test_shock_run SOURCES test_shock_run.cpp)
# The default case under -200, +200 and +550 G (the study's findings); minutes.
opshock_add_test(test_shock_run_long SOURCES test_shock_run_long.cpp LABELS long)
# The shock run's energy balance within its derived bound (+200 G, coarse grid), and far
# outside it with a mis-signed work.
opshock_add_test(test_energy_balance SOURCES test_energy_balance.cpp)
# The same through a +600 G break and slaps, with the contact's, the air bearing's and the
# damping's work mis-signed (a run of seconds: long).
opshock_add_test(test_energy_balance_long SOURCES test_energy_balance_long.cpp LABELS long)
# The inverse tool (opshock fit): the measured-modes reader, the objective's exact gradient
# against finite differences, recovery of perturbed parameters (also across a mode crossing),
# noisy data from several starts, the parameter choice, and the defaults as the fit of the
# shipped reference modes (tools/examples/suspension_modes_1inch.csv).
opshock_add_test(test_suspension_fit SOURCES test_suspension_fit.cpp)
# The opshock command as a user runs it (tests/test_cli.sh): help, print-default re-read by
# check-config, --set, exit status 2 on bad input, each subcommand's result files, fit, sweeps
# and parameter studies, locally and, when built with MPI, over mpirun's ranks. The cases are
# the script's (test_cli.sh --list, read again whenever the script changes), each the test
# cli_CASE; a case named *-mpi needs opshock built with MPI, one named *-long is labelled long.
execute_process(COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh --list
                OUTPUT_VARIABLE cli_cases RESULT_VARIABLE cli_list_status)
if(NOT cli_list_status EQUAL 0 OR NOT cli_cases)
  message(FATAL_ERROR "tests/test_cli.sh --list failed (${cli_list_status})")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh)
string(STRIP "${cli_cases}" cli_cases)
string(REPLACE "\n" ";" cli_cases "${cli_cases}")
foreach(cli_case IN LISTS cli_cases)
  if(cli_case MATCHES "-mpi$" AND NOT OPSHOCK_WITH_MPI)
    continue()
  endif()
  add_test(NAME cli_${cli_case}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:opshock> ${cli_case}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli/${cli_case})
  # A case named *-long runs for tens of seconds: label "long".
  if(cli_case MATCHES "-long$")
    set_tests_properties(cli_${cli_case} PROPERTIES LABELS long)
  else()
    set_tests_properties(cli_${cli_case} PROPERTIES LABELS fast)
  endif()
endforeach()

# The partitioned coupling scheme: subsystem views' Jacobians (finite differences, the full
# Jacobian's blocks), one step partitioned vs monolithic, a moderate shock run with both.
opshock_add_test(test_partitioned SOURCES test_partitioned.cpp)
# The elastic-perfectly-plastic half-space contact against Hertz (sphere), the line contact,
# the flat punch and the fully plastic limit; its pressure derivative against finite differences.
opshock_add_test(test_elastic_contact SOURCES test_elastic_contact.cpp)
# A free rigid slider dropped flat, on an edge and on a corner: the configured restitution and
# the peak force's convergence in the contact resolution (each runs far longer than a fast
# test: long).
opshock_add_test(test_slider_drop SOURCES test_slider_drop.cpp LABELS long)
# Seeded random-mutation fuzzing of the input readers (tests/fuzz/fuzz_readers.cpp): one test
# per reader, from its corpus tests/fuzz/corpus/TARGET, seed 1, bounded by an input count and by
# 10 s, whichever comes first: the count makes a Release run on an idle machine reproducible,
# the time bound keeps the sanitizer build and a loaded machine to at most 50 s per build.
add_executable(fuzz_readers fuzz/fuzz_readers.cpp fuzz/fuzz_targets.cpp fuzz/mutator.cpp)
target_link_libraries(fuzz_readers PRIVATE opshock::analysis opshock::inverse opshock::build_flags
                      CLI11::CLI11)
foreach(fuzz_run config:60000 shock_table:300000 modal_csv:300000 measured_modes:300000
                 rail_file:80000)
  string(REPLACE ":" ";" fuzz_run "${fuzz_run}")
  list(GET fuzz_run 0 fuzz_target)
  list(GET fuzz_run 1 fuzz_inputs)
  add_test(NAME fuzz_${fuzz_target}
           COMMAND fuzz_readers ${fuzz_target}
                   ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${fuzz_target}
                   --seed 1 --max-inputs ${fuzz_inputs} --max-seconds 10
                   --findings-dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz-findings)
  set_tests_properties(fuzz_${fuzz_target} PROPERTIES LABELS fast TIMEOUT 120)
endforeach()
# The Python module's pytest suites (tools/python/tests), one test per file, when the module is
# built; the full-size run compared with the command bit for bit is long.
if(TARGET opshock_python)
  foreach(python_suite config runs studies example)
    add_test(NAME python_${python_suite}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -m "not long"
                     ${PROJECT_SOURCE_DIR}/tools/python/tests/test_${python_suite}.py)
    set_tests_properties(python_${python_suite} PROPERTIES LABELS fast ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/tools/python;PYTHONDONTWRITEBYTECODE=1;OPSHOCK_EXECUTABLE=$<TARGET_FILE:opshock>")
  endforeach()
  add_test(NAME python_default_run
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -m long
                   ${PROJECT_SOURCE_DIR}/tools/python/tests/test_runs.py)
  set_tests_properties(python_default_run PROPERTIES LABELS long ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/tools/python;PYTHONDONTWRITEBYTECODE=1;OPSHOCK_EXECUTABLE=$<TARGET_FILE:opshock>")
endif()
