# The basin benchmark's generator (bench/basin_model.py) at a small size:
# its model meshes in quad and tri mode with the report's invariants, and
# its gmsh twin meshes in gmsh to the same area (1e-3 relative: gmsh's
# outline spline is not aqmesh's B-spline), so the benchmark compares the
# two programs on one geometry.
set(_bm_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_out/bench_basin)
foreach(_e quad tri)
  add_test(NAME cli_bench_basin_model_${_e}
    COMMAND sh -c "rm -rf '${_bm_dir}_${_e}' && mkdir -p '${_bm_dir}_${_e}' && '${Python3_EXECUTABLE}' '${PROJECT_SOURCE_DIR}/bench/basin_model.py' 8000 '${_bm_dir}_${_e}/b' && '$<TARGET_FILE:aqmesh>' '${_bm_dir}_${_e}/b.aqm' -o '${_bm_dir}_${_e}/out' --elements ${_e} --quiet && '${Python3_EXECUTABLE}' '${CMAKE_CURRENT_LIST_DIR}/check_report.py' '${_bm_dir}_${_e}/out' --elements ${_e}")
  set_tests_properties(cli_bench_basin_model_${_e} PROPERTIES LABELS quick)
endforeach()
aq_python_with(_aq_gmshpy "import gmsh" AQ_GMSH_PYTHON)
if(_aq_gmshpy)
  add_test(NAME cli_bench_basin_gmsh_twin_same_area
    COMMAND sh -c "'${_aq_gmshpy}' -c \"
import gmsh, json, sys
gmsh.initialize(); gmsh.option.setNumber('General.Verbosity', 1)
gmsh.open('${_bm_dir}_quad/b.geo'); gmsh.model.mesh.generate(2)
area = 0.0
for dim, tag in gmsh.model.getEntities(2):
    t, e, n = gmsh.model.mesh.getElements(2, tag)
    for et, conn in zip(t, n):
        q = gmsh.model.mesh.getElementProperties(et)[3]
        for k in range(0, len(conn), q):
            xy = [gmsh.model.mesh.getNode(int(c))[0][:2] for c in conn[k:k + q]]
            area += 0.5 * sum(xy[i][0] * xy[(i + 1) % q][1] - xy[(i + 1) % q][0] * xy[i][1] for i in range(q))
r = json.load(open('${_bm_dir}_quad/out/report.json'))
a = sum(d['area']['mesh'] for d in r['domains'])
print('gmsh area', area, 'aqmesh area', a)
sys.exit(0 if abs(area - a) < 1e-3 * a else 1)
\"")
  set_tests_properties(cli_bench_basin_gmsh_twin_same_area PROPERTIES LABELS quick DEPENDS cli_bench_basin_model_quad)
endif()
