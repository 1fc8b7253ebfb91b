# ctest -P script: runs `${BENCH} --quick` and checks that it exits 0 and prints a row with
# numbers for each case plus the ratio line. Timing is not asserted.
execute_process(COMMAND "${BENCH}" --quick
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 100)
message("${out}")
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "airpath_bench_hop --quick failed (${rc}):\n${err}")
endif()
set(number "[0-9]+\\.[0-9]+")
foreach(row "\\(a\\) raw" "\\(b\\) airpath")
  if(NOT out MATCHES "${row} +[0-9]+ +${number} +${number} +${number} +${number}")
    message(FATAL_ERROR "no result row for '${row}' in the output")
  endif()
endforeach()
set(ratio "ratio \\(b\\)/\\(a\\): median ${number}, p99 ${number}; target [^:]*: (PASS|FAIL)")
if(NOT out MATCHES "${ratio}")
  message(FATAL_ERROR "no ratio line in the output")
endif()
