// An internal-carotid-like artery (the seed's example, Torii et al. 2006, section 3): lumen diameter
// 4 mm, wall 0.4 mm, a siphon-like centreline with two sharp bends, about 50 mm long, in metres.
// Centreline: 12 mm straight inlet along +z from the origin (room for the Womersley profile), a
// 150 degree bend of radius 5 mm, 5 mm straight, a 120 degree bend of radius 4.5 mm turned 140
// degrees about the tangent (back and out of the first bend's plane), 10 mm straight outlet.
// Fluid and wall meshes from one gmsh model (conforming interface), written as two files:
//   gmsh ica.geo -parse_and_exit                          coarse tetrahedra, here (the test size)
//   gmsh -setnumber level 1 ica.geo -parse_and_exit       seed-size tetrahedra
//   gmsh -setnumber hex 1 [-setnumber level 1] ica.geo -parse_and_exit   hexahedra
//   -setstring outdir DIR, -setnumber msh22 1 (MSH 2.2 instead of 4.1), -setstring name NAME
// Files: <outdir>/<name>-fluid.msh, <outdir>/<name>-solid.msh, name = tet-coarse, tet-seed,
// hex-coarse or hex-seed.
// Groups: fluid: volume "fluid"; surfaces "inlet" (z = 0), "outlet", "wall".
//         solid: volume "solid"; surfaces "interface" (= "wall"), "outer", "fixed_inlet",
//         "fixed_outlet" (the wall's end rings).
DefineConstant[ R = 2.0e-3, hw = 0.4e-3 ];          // lumen radius, wall thickness
DefineConstant[ level = 0, hex = 0, msh22 = 0 ];  // level 0: coarse, 1: seed size
// tetrahedra: element size at the lumen wall and in the wall, and on the axis
lcw[] = {0.55e-3, 0.37e-3};
lcc[] = {0.8e-3, 0.24e-3};
DefineConstant[ lc_wall = lcw[level], lc_core = lcc[level] ];
// hexahedra: per quarter circumference, core-to-wall (graded), through the wall, axial length
nq[] = {5, 10};
nrfs[] = {3, 4};
dzs[] = {1.0e-3, 0.475e-3};
DefineConstant[ n = nq[level], nrf = nrfs[level], grf = 0.85, nrw = 2, dz = dzs[level] ];
DefineConstant[ outdir = CurrentDirectory ];
DefineConstant[ name = StrCat(StrChoice(hex == 1, "hex", "tet"), StrChoice(level == 0, "-coarse", "-seed")) ];
fluid_file = StrCat(outdir, "/", name, "-fluid.msh");
solid_file = StrCat(outdir, "/", name, "-solid.msh");
deg = Pi / 180;
nseg = 5;
seg_type[] = {0, 1, 0, 1, 0};
seg_len[] = {12e-3, 5e-3, 5e-3, 4.5e-3, 10e-3};
seg_angle[] = {0, 150 * deg, 0, 120 * deg, 0};
seg_roll[] = {0, 0, 0, 140 * deg, 0};
Include "../../tools/geometry/vessel.geo";
