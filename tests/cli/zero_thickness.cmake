# A layer of zero thickness everywhere (two surfaces at z = 10) gave exit 0
# and a 3D mesh without cells, with no word (issue 20): the program exits 1
# naming the layer's line and writes no output folder.
set(_zt_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_out/zero_thickness)
add_test(NAME cli_zero_thickness_layer_is_refused
  COMMAND sh -c "rm -rf '${_zt_dir}' && mkdir -p '${_zt_dir}' && printf 'aqmesh 1\\npoint 1 0 0 1\\npoint 2 10 0 1\\npoint 3 10 10 1\\npoint 4 0 10 1\\ndomain A material 1\\nloop 1 2 3 4\\nsurface top constant 10\\nsurface top2 constant 10\\nlayer L1 top top2 sublayers 1 material 1\\n' > '${_zt_dir}/zero.aqm' && out=$('$<TARGET_FILE:aqmesh>' '${_zt_dir}/zero.aqm' -o '${_zt_dir}/out' 2>&1); st=$?; echo \"$out\"; test $st -eq 1 && test ! -e '${_zt_dir}/out' && echo \"$out\" | grep -q \"zero.aqm:10: error: layer 'L1' has zero thickness everywhere\"")
set_tests_properties(cli_zero_thickness_layer_is_refused PROPERTIES LABELS quick)

# With `option min-thickness` the same layer pinches out everywhere: the run
# succeeds, the log and report.json (mesh3d.warnings) name the dropped
# layer's line, and the 3D mesh has only the other layer's cells.
set(_zd_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_out/zero_thickness_dropped)
add_test(NAME cli_zero_thickness_layer_dropped_with_warning
  COMMAND sh -c "rm -rf '${_zd_dir}' && mkdir -p '${_zd_dir}' && printf 'aqmesh 1\\npoint 1 0 0 1\\npoint 2 10 0 1\\npoint 3 10 10 1\\npoint 4 0 10 1\\ndomain A material 1\\nloop 1 2 3 4\\noption min-thickness 0.5\\nsurface top constant 10\\nsurface top2 constant 10\\nsurface base constant 0\\nlayer L1 top top2 sublayers 1 material 1\\nlayer L2 top2 base sublayers 2 material 2\\n' > '${_zd_dir}/zero.aqm' && out=$('$<TARGET_FILE:aqmesh>' '${_zd_dir}/zero.aqm' -o '${_zd_dir}/out' --quiet 2>&1); st=$?; echo \"$out\"; test $st -eq 0 && echo \"$out\" | grep -q \"warning: .*zero.aqm:12: layer 'L1' has no cell\" && '${Python3_EXECUTABLE}' -c \"import json,sys; r=json.load(open('${_zd_dir}/out/report.json')); w=r['mesh3d']['warnings']; ls=r['mesh3d']['volume_oracle']['layers']; print(w); sys.exit(0 if len(w)==1 and \\\"layer 'L1'\\\" in w[0] and ls[0]['cells']==0 and ls[1]['cells']>0 and r['mesh3d']['cells']==ls[1]['cells'] else 1)\"")
set_tests_properties(cli_zero_thickness_layer_dropped_with_warning PROPERTIES LABELS quick)
