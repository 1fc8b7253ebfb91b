# ctest smoke run of bench_detect: it must finish (exit 0: the pipelines agree) and print
# its table; the timings themselves are not asserted (this machine is noisy).
execute_process(COMMAND ${BENCH} --smoke RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "bench_detect --smoke exited with ${rc}")
endif()
foreach(row "video sequence +clean" "video sequence +noisy" "isolated frames +clean"
            "isolated frames +noisy" "centroid agreement")
  if(NOT out MATCHES "${row}")
    message(FATAL_ERROR "bench_detect --smoke printed no '${row}' row")
  endif()
endforeach()
