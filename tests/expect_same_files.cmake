# expect_same_files(A B MESSAGE): fail with MESSAGE unless files A and B are
# byte-identical (the determinism checks of cli_determinism and cli_mpi).
function(expect_same_files a b message)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${a}" "${b}" RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "${message}")
  endif()
endfunction()
