# A layer of zero thickness everywhere (two surfaces at z = 10) gave exit 0
# and a 3D mesh without cells, with no word (issue 20): the program exits 1
# naming the layer's line and writes no output folder.
set(_zt_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_out/zero_thickness)
add_test(NAME cli_zero_thickness_layer_is_refused
  COMMAND sh -c "rm -rf '${_zt_dir}' && mkdir -p '${_zt_dir}' && printf 'aqmesh 1\\npoint 1 0 0 1\\npoint 2 10 0 1\\npoint 3 10 10 1\\npoint 4 0 10 1\\ndomain A material 1\\nloop 1 2 3 4\\nsurface top constant 10\\nsurface top2 constant 10\\nlayer L1 top top2 sublayers 1 material 1\\n' > '${_zt_dir}/zero.aqm' && out=$('$<TARGET_FILE:aqmesh>' '${_zt_dir}/zero.aqm' -o '${_zt_dir}/out' 2>&1); st=$?; echo \"$out\"; test $st -eq 1 && test ! -e '${_zt_dir}/out' && echo \"$out\" | grep -q \"zero.aqm:10: error: layer 'L1' has zero thickness everywhere\"")
