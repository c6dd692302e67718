# The demo performer through the live stream gives the --recording timeline (issue 14 item 3):
#   1. puppetry-puppet --recording DEMO                                   -> OUT/rec/timeline.json
#   2. puppetry-record --replay DEMO --rate 0 | puppetry-puppet --stream - --stream-overflow block
#      (lossless back-pressure): timeline.json identical to 1
#   3. puppetry-record --replay DEMO --rate 2 | puppetry-puppet --stream -   (paced, the default
#      drop-oldest queue): the same mode on >= 99 % of the recording's frames
# Args: -DPUPPET=... -DRECORD=... -DDEMO=... -DOUT=...
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})

function(check_ok what rcs out err)
  foreach(rc ${rcs})
    if(NOT rc STREQUAL "0")
      message(FATAL_ERROR "${what}: exit status ${rcs}\nstdout: ${out}\nstderr: ${err}")
    endif()
  endforeach()
  message(STATUS "${what}: ${err}")
endfunction()

function(modes file var)
  file(READ ${file} text)
  string(REGEX MATCHALL "{\"mode\":\"[A-Z]+\"" m "${text}")
  set(${var} "${m}" PARENT_SCOPE)
endfunction()

execute_process(COMMAND ${PUPPET} --recording ${DEMO} --quiet --out ${OUT}/rec
                RESULTS_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 240)
check_ok("--recording" "${rc}" "${out}" "${err}")

execute_process(COMMAND ${RECORD} --replay ${DEMO} --rate 0
                COMMAND ${PUPPET} --stream - --stream-overflow block --quiet --out ${OUT}/block
                RESULTS_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 240)
check_ok("--replay --rate 0 | --stream - --stream-overflow block" "${rc}" "${out}" "${err}")
file(READ ${OUT}/rec/timeline.json a)
file(READ ${OUT}/block/timeline.json b)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "--stream - --stream-overflow block: timeline.json differs from --recording's")
endif()

execute_process(COMMAND ${RECORD} --replay ${DEMO} --rate 2
                COMMAND ${PUPPET} --stream - --quiet --out ${OUT}/paced
                RESULTS_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 240)
check_ok("--replay --rate 2 | --stream -" "${rc}" "${out}" "${err}")
modes(${OUT}/rec/timeline.json ma)
modes(${OUT}/paced/timeline.json mb)
list(LENGTH ma na)
list(LENGTH mb nb)
if(na LESS 1000)
  message(FATAL_ERROR "--recording: only ${na} frames in its timeline")
endif()
set(same 0)
math(EXPR last "${na} - 1")
if(nb LESS na)
  math(EXPR last "${nb} - 1")
endif()
foreach(k RANGE ${last})
  list(GET ma ${k} x)
  list(GET mb ${k} y)
  if(x STREQUAL y)
    math(EXPR same "${same} + 1")
  endif()
endforeach()
math(EXPR permille "${same} * 1000 / ${na}")
message(STATUS "--replay --rate 2 | --stream -: ${nb} frames, the mode of --recording on ${same} of ${na} (${permille} per mille)")
if(permille LESS 990)
  message(FATAL_ERROR "--stream -: the same mode on ${permille} per mille of the frames, under 990")
endif()
