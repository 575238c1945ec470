# End-to-end tests: the real CLI on synthetic data and on ../shared/data/pcl.
function(gts_e2e name script)
  add_test(NAME e2e_${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:gtstudio-cli>
            ${CMAKE_CURRENT_BINARY_DIR}/tmp/${name} ${GTS_SHARED_DIR})
  set_tests_properties(e2e_${name} PROPERTIES LABELS e2e TIMEOUT 600)
endfunction()

gts_e2e(roundtrip cli_roundtrip.sh)
gts_e2e(errors cli_errors.sh)
gts_e2e(pcd_folder cli_pcd_folder.sh)
gts_e2e(visibility cli_visibility.sh)
gts_e2e(score cli_score.sh)
gts_e2e(export cli_export.sh)
gts_e2e(bad_data cli_bad_data.sh)
gts_e2e(kill cli_kill.sh)
gts_e2e(train cli_train.sh)
gts_e2e(blend cli_blend.sh)
gts_e2e(shards cli_shards.sh)
