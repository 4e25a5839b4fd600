// Pressure-pulse tube (Formaggia et al. 2001): a straight compliant tube along +z, in metres.
// Inlet at z = 0, outlet at z = L. Fluid and wall meshes from one gmsh model (conforming: the
// fluid's "wall" nodes are the solid's "interface" nodes), written as two files:
//   gmsh pulse-tube.geo -parse_and_exit                                 coarse tetrahedra, here
//   gmsh -setnumber level 1 pulse-tube.geo -parse_and_exit              fine tetrahedra
//   gmsh -setnumber hex 1 pulse-tube.geo -parse_and_exit                coarse hexahedra
//   gmsh -setstring outdir /tmp/x -setnumber msh22 1 pulse-tube.geo -parse_and_exit   elsewhere, MSH 2.2
// Files: <outdir>/<name>-fluid.msh, <outdir>/<name>-solid.msh, name = tet-coarse, tet-fine,
// hex-coarse or hex-fine (or -setstring name ...).
// Groups: fluid: volume "fluid"; surfaces "inlet", "outlet", "wall".
//         solid: volume "solid"; surfaces "interface" (= "wall"), "outer", "fixed_inlet" (z = 0 ring),
//         "fixed_outlet" (z = L ring).
// Any size below can be overridden with -setnumber NAME VALUE.
DefineConstant[ L = 0.05, R = 0.005, hw = 0.001 ]; // length, inner radius, wall thickness
DefineConstant[ level = 0, hex = 0, msh22 = 0 ];  // level 0: coarse, 1: fine
// tetrahedra: element size at the lumen wall and through the wall, and on the axis
lcw[] = {1.0e-3, 0.5e-3};
lcc[] = {1.5e-3, 0.75e-3};
DefineConstant[ lc_wall = lcw[level], lc_core = lcc[level] ];
// hexahedra: per quarter circumference, core-to-wall, through the wall, axial length
nq[] = {6, 10};
nrfs[] = {4, 6};
nrws[] = {2, 3};
dzs[] = {1.25e-3, 0.625e-3};
DefineConstant[ n = nq[level], nrf = nrfs[level], grf = 0.9, nrw = nrws[level], dz = dzs[level] ];
DefineConstant[ outdir = CurrentDirectory ];
DefineConstant[ name = StrCat(StrChoice(hex == 1, "hex", "tet"), StrChoice(level == 0, "-coarse", "-fine")) ];
fluid_file = StrCat(outdir, "/", name, "-fluid.msh");
solid_file = StrCat(outdir, "/", name, "-solid.msh");
nseg = 1;
seg_type[] = {0};
seg_len[] = {L};
seg_angle[] = {0};
seg_roll[] = {0};
Include "../../tools/geometry/vessel.geo";
