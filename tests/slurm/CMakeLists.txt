# `ipbench slurm`. Without a cluster (fake sbatch & co.), in every leg: the generated scripts and bad input.
add_test(NAME slurm.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm_cli.sh $<TARGET_FILE:ipbench>
         ${CMAKE_CURRENT_BINARY_DIR}/tmp/cli)
set_tests_properties(slurm.cli PROPERTIES TIMEOUT 120)

# On a real single-node Slurm (scripts/slurm/local_slurm.sh; the normal leg installs slurm-wlm and munge, the
# sanitized one does not): one test per sharded command, test_slurm_<case>.sh, one at a time (the lock), each
# with Slurm of its own in its own state folder.
if(IPBENCH_SANITIZE)
  return()
endif()
foreach(case table4 sweep)
  add_test(NAME slurm.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm_${case}.sh $<TARGET_FILE:ipbench> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/tmp/${case} $<TARGET_FILE:isolation_fault_plugin>)
  set_tests_properties(slurm.${case} PROPERTIES TIMEOUT 900 RESOURCE_LOCK slurm PROCESSORS 2)
endforeach()
