// A small bent vessel for tests/fluid_kernel/test_curved_newton.py: lumen radius 2 mm, 3 mm straight,
// a 90 degree bend of centreline radius 5 mm (R_bend / R = 2.5, as the ICA's first genu, cases/ica),
// 3 mm straight; hexahedra, 12 around, 2 radial layers, 1 mm axial layers (796 fluid nodes).
// The bend is rolled 30 degrees about the inflow axis, so that the outlet is oblique to the axes.
//   gmsh bent.geo -parse_and_exit -setstring outdir DIR      -> DIR/bent-fluid.msh, DIR/bent-solid.msh
DefineConstant[ R = 2.0e-3, hw = 0.4e-3 ];
DefineConstant[ level = 0, hex = 1, msh22 = 0 ];
lcw[] = {0.55e-3, 0.37e-3};
lcc[] = {0.8e-3, 0.24e-3};
DefineConstant[ lc_wall = lcw[level], lc_core = lcc[level] ];
DefineConstant[ n = 3, nrf = 2, grf = 0.85, nrw = 1, dz = 1.0e-3 ];
DefineConstant[ outdir = CurrentDirectory ];
DefineConstant[ name = "bent" ];
fluid_file = StrCat(outdir, "/", name, "-fluid.msh");
solid_file = StrCat(outdir, "/", name, "-solid.msh");
deg = Pi / 180;
nseg = 3;
seg_type[] = {0, 1, 0};
seg_len[] = {3e-3, 5e-3, 3e-3};
seg_angle[] = {0, 90 * deg, 0};
seg_roll[] = {0, 30 * deg, 0};
Include "../../tools/geometry/vessel.geo";
