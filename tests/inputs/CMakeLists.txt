# Inputs: skeleton sources, the recording format, dataset readers, normalisation, the performer
# simulator and the tracker filter.
set(_inputs_sources test_skeleton_source.cpp test_datasets.cpp test_normaliser.cpp test_simulator.cpp test_filter.cpp test_tracker_model.cpp)
set(_inputs_libs)
if(TARGET puppetry::json)
  list(APPEND _inputs_sources test_recording.cpp test_mediapipe.cpp test_k4abt.cpp)
  list(APPEND _inputs_sources test_stream.cpp)  # the live stream (adapters/stream); the TU with alloc_hook.hpp
  list(APPEND _inputs_libs puppetry::json)
endif()
puppetry_add_test(NAME test_inputs SOURCES ${_inputs_sources} LIBS ${_inputs_libs})

# puppetry-openni-check error paths, without hardware: no sensor, a missing .oni, a file that is
# not an .oni recording. (On a machine with a sensor attached, the first one is skipped.)
if(TARGET puppetry-openni-check)
  set_property(GLOBAL APPEND PROPERTY PUPPETRY_TEST_TARGETS puppetry-openni-check)
  set(_check $<TARGET_FILE:puppetry-openni-check>)
  set(_junk ${CMAKE_CURRENT_BINARY_DIR}/not_a_recording.oni)
  file(WRITE ${_junk} "not an OpenNI recording\n")
  if(NOT DEFINED ENV{PUPPETRY_HAVE_SENSOR})
    add_test(NAME openni_check_no_device
             COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${_check}" -DEXPECT_RC=3
                     "-DEXPECT_MESSAGE=puppetry-openni-check: no OpenNI2 device found"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
  endif()
  add_test(NAME openni_check_missing_oni
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${_check};--oni;${CMAKE_CURRENT_BINARY_DIR}/missing.oni" -DEXPECT_RC=3
                   "-DEXPECT_MESSAGE=cannot open recording '[^']*missing.oni': file not found"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
  add_test(NAME openni_check_not_an_oni
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${_check};--oni;${_junk}" -DEXPECT_RC=3
                   "-DEXPECT_MESSAGE=cannot open recording '[^']*not_a_recording.oni'"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
  add_test(NAME openni_check_bad_argument
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${_check};--bogus" -DEXPECT_RC=1
                   "-DEXPECT_MESSAGE=unknown argument '--bogus'"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
  set_tests_properties(openni_check_missing_oni openni_check_not_an_oni openni_check_bad_argument
                       PROPERTIES TIMEOUT 60)
  # Under ASan (the sanitizer tree): OpenNI2 2.2's initialize() leaks ~2 kB blocks of its own
  # (drivers loaded and unloaded; LeakSanitizer, 6-7 blocks, none from puppetry's code), in the
  # two tests that reach it. Leak detection is off for those two only; every other check stays on.
  if(PUPPETRY_SANITIZE)
    set(_openni_asan "ASAN_OPTIONS=abort_on_error=1:detect_leaks=0:strict_string_checks=1:detect_stack_use_after_return=1")
    set_tests_properties(openni_check_not_an_oni PROPERTIES ENVIRONMENT "${_openni_asan}")
    if(TEST openni_check_no_device)
      set_tests_properties(openni_check_no_device PROPERTIES ENVIRONMENT "${_openni_asan}")
    endif()
  endif()
endif()

# The adapter's NiTE2 code path against a scripted stand-in for NiTE2 (closed, not distributed).
if(PUPPETRY_OPENNI2_INCLUDE_DIR AND PUPPETRY_OPENNI2_LIBRARY)
  puppetry_add_test(NAME test_inputs_openni SOURCES test_openni_fake.cpp LIBS ${PUPPETRY_OPENNI2_LIBRARY})
  target_include_directories(test_inputs_openni PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fake_nite ${PUPPETRY_OPENNI2_INCLUDE_DIR})
  target_compile_definitions(test_inputs_openni PRIVATE PUPPETRY_HAVE_NITE2=1)
endif()

# Zero allocation on the runtime input path (a counting global allocator: its own executable).
puppetry_add_test(NAME test_inputs_alloc SOURCES test_inputs_alloc.cpp)

# puppetry-record on a real UTKinect file (skipped without the data): 30 Hz tracker15 recording.
if(TARGET puppetry-record AND EXISTS ${PUPPETRY_DEFAULT_DATA}/kinect/utkinect_action3d/joints_s03_e01.txt)
  set_property(GLOBAL APPEND PROPERTY PUPPETRY_TEST_TARGETS puppetry-record)
  set(_rec ${CMAKE_CURRENT_BINARY_DIR}/utkinect_s03.jsonl)
  add_test(NAME puppetry_record_utkinect
           COMMAND ${CMAKE_COMMAND}
                   "-DCOMMAND=$<TARGET_FILE:puppetry-record>;utkinect;${PUPPETRY_DEFAULT_DATA}/kinect/utkinect_action3d/joints_s03_e01.txt;${_rec};--tracker15;--rate;30"
                   -DEXPECT_RC=0 "-DEXPECT_MESSAGE=: 3563 frames" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
  add_test(NAME puppetry_record_info
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:puppetry-record>;info;${_rec}" -DEXPECT_RC=0
                   "-DEXPECT_MESSAGE=joint_set: tracker15 \\(15 joints\\).*frames: 3563.*largest step: 7.933 s"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
  set_tests_properties(puppetry_record_info PROPERTIES DEPENDS puppetry_record_utkinect)
  add_test(NAME puppetry_record_bad_file
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:puppetry-record>;info;${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt"
                   -DEXPECT_RC=2 "-DEXPECT_MESSAGE=CMakeLists.txt:1: bad JSON"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
endif()

# The live stream end to end (issue 14 item 3): the demo performer through puppetry-puppet
# --stream - (lossless and paced) and --stream udp:PORT gives the --recording timeline.
if(TARGET puppetry-puppet AND TARGET puppetry-record)
  set_property(GLOBAL APPEND PROPERTY PUPPETRY_TEST_TARGETS puppetry-puppet puppetry-record)
  set(_demo ${PUPPETRY_SOURCE_DIR}/data/demo/performer.jsonl)
  set(_sout ${CMAKE_CURRENT_BINARY_DIR}/stream_e2e)
  add_test(NAME puppet_stream_stdin
           COMMAND ${CMAKE_COMMAND} -DPUPPET=$<TARGET_FILE:puppetry-puppet> -DRECORD=$<TARGET_FILE:puppetry-record>
                   -DDEMO=${_demo} -DOUT=${_sout} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_stream.cmake)
  set_tests_properties(puppet_stream_stdin PROPERTIES TIMEOUT 600)
  if(UNIX)
    add_test(NAME puppet_stream_udp
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_stream_udp.sh $<TARGET_FILE:puppetry-puppet>
                     $<TARGET_FILE:puppetry-record> ${_demo} ${CMAKE_CURRENT_BINARY_DIR}/stream_udp
                     ${_sout}/rec/timeline.json 990)
    set_tests_properties(puppet_stream_udp PROPERTIES TIMEOUT 300 DEPENDS puppet_stream_stdin)
  endif()
endif()
