# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
# The standard tabular benchmarks shipped in examples/mdp/ (FrozenLake 4x4 and 8x8, CliffWalking 4x12,
# Taxi): each is what examples/mdp/make-standard.py writes from the environments' rules, reads with
# the shape and absorbing states of those rules, and runs heatmap, train and replay end to end.
#   cmake -DSIM=<bdd-sim> -DWORK=<dir> -DSOURCE=<source> [-DPYTHON=<python3>] -P standard_mdps.cmake
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(mdps ${SOURCE}/examples/mdp)

function(run)
  execute_process(COMMAND ${SIM} ${ARGN} WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "bdd-sim ${ARGN}: exit ${rc}\nstdout: ${out}\nstderr: ${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

if(PYTHON)
  execute_process(COMMAND ${PYTHON} ${mdps}/make-standard.py ${WORK} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "make-standard.py failed: ${err}")
  endif()
endif()

# name, states, actions, absorbing states, one legal (x, u, r, x_next) step
set(envs "frozenlake-4x4|16|4|5 7 11 12 15|0,1,0,4"
         "frozenlake-8x8|64|4|19 29 35 41 42 46 49 52 54 59 63|0,2,0,1"
         "cliffwalking-4x12|48|4|37 38 39 40 41 42 43 44 45 46 47|36,1,-100,36"
         "taxi|500|6|0 5 10 15 20 25 30 35 40 45 50 55 60 65 70 75 80 85 90 95 100.*495|16,5,20,16")
foreach(env IN LISTS envs)
  string(REPLACE "|" ";" fields "${env}")
  list(GET fields 0 name)
  list(GET fields 1 states)
  list(GET fields 2 actions)
  list(GET fields 3 absorbing)
  list(GET fields 4 step)
  set(file ${mdps}/${name}.mdp)
  if(PYTHON)
    file(READ ${file} shipped)
    file(READ ${WORK}/${name}.mdp generated)
    if(NOT shipped STREQUAL generated)
      message(FATAL_ERROR "examples/mdp/${name}.mdp is not what make-standard.py writes: regenerate it")
    endif()
  endif()
  run(mdp ${file})
  if(NOT last_out MATCHES "states=${states}\nactions=${actions}\n.*absorbing=${absorbing}\n.*detector_shape=supported")
    message(FATAL_ERROR "bdd-sim mdp ${name}.mdp printed: ${last_out}")
  endif()
  set(points --agent-episodes 2,6 --adversary-episodes 1,3 --trials 4)
  if(name STREQUAL "taxi")  # 3000 cells and a dense 1.5-million-entry model: one point, two trials
    set(points --agent-episodes 2 --adversary-episodes 1 --trials 2)
  endif()
  run(heatmap --mdp ${file} ${points} --detect-steps 2000 --out-dir ${name}-heatmap)
  file(STRINGS ${WORK}/${name}-heatmap/heatmap.csv rows)
  list(LENGTH rows n)
  if(n LESS 2)
    message(FATAL_ERROR "heatmap --mdp ${name}.mdp wrote no points")
  endif()
  run(train --mdp ${file} --agent-episodes 10 --out-dir ${name}-train)
  file(READ ${WORK}/${name}-train/q_hat.hpp header)
  if(NOT header MATCHES "q_hat_q16_16.${states}..${actions}. = ")
    message(FATAL_ERROR "train --mdp ${name}.mdp: the header does not hold a ${states}x${actions} table")
  endif()
  file(WRITE ${WORK}/${name}-steps.csv "${step}\n${step}\n")
  execute_process(COMMAND ${SIM} replay --q ${name}-train/q_hat.csv --trajectory ${name}-steps.csv --gamma 0.9
                          --epsilon-bar 1000 WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "breach=0")
    message(FATAL_ERROR "replay on ${name}: exit ${rc}\n${out}\n${err}")
  endif()
endforeach()
message(STATUS "standard MDPs: FrozenLake 4x4 and 8x8, CliffWalking 4x12 and Taxi read, simulate, train and replay")
