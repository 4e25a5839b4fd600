// A Y-shaped bifurcation: a parent vessel branching into two daughters (cases/bifurcation/README.md).
// Its fluid mesh serves two-outlets.yaml; its surface, smoothed, is the sample lumen.stl of the rigid
// and elastic scenes (make_sample_stl.py).
//   gmsh -3 bifurcation.geo -setnumber lc 0.8e-3 -format msh41 -o bifurcation-coarse.msh   (two-outlets.yaml)
//   gmsh -3 bifurcation.geo -format msh41 -o bifurcation-fluid.msh                          (lc = 0.5 mm)
// In metres: the parent, radius R, runs along +z from the inlet at the origin to z = Lp, where it
// ends in a ball of its own radius (tangent to it: no edge); from the ball's centre two daughters of
// radius rd (outlet_2's: rd2 if given) run Ld along directions at +-ang degrees from +z in the x-z plane (outlet_1 towards +x,
// outlet_2 towards -x). OpenCASCADE's union of the four solids; linear tetrahedra of size lc. Groups:
// volume "fluid"; surfaces "inlet" (z = 0), "outlet_1", "outlet_2" (the daughters' flat ends) and
// "wall" (the rest: the lumen surface, with sharp edges where the daughters leave the ball and meet
// each other at the carina).
SetFactory("OpenCASCADE");
DefineConstant[ R = 2.0e-3, Lp = 12e-3, rd = 1.5e-3, Ld = 15e-3, ang = 30, lc = 0.5e-3, rd2 = 0 ];
// rd2 > 0: outlet_2's daughter has that radius instead of rd (ctest fluid-windkessel_tune's Murray split)
r2 = (rd2 > 0) ? rd2 : rd;
a = ang * Pi / 180;
Cylinder(1) = {0, 0, 0, 0, 0, Lp, R};
Sphere(2) = {0, 0, Lp, R};
Cylinder(3) = {0, 0, Lp, Ld * Sin(a), 0, Ld * Cos(a), rd};
Cylinder(4) = {0, 0, Lp, -Ld * Sin(a), 0, Ld * Cos(a), r2};
v() = BooleanUnion{ Volume{1}; Delete; }{ Volume{2, 3, 4}; Delete; };
If (#v() != 1)
  Error("bifurcation.geo: the union of the parent, the ball and the daughters is %g volumes, not one", #v());
EndIf
eps = 1e-6;
inlet() = Surface In BoundingBox{-R - eps, -R - eps, -eps, R + eps, R + eps, eps};
ex = Ld * Sin(a); ez = Lp + Ld * Cos(a); ext = rd + eps;
o1() = Surface In BoundingBox{ex - ext, -ext, ez - ext, ex + ext, ext, ez + ext};
ext2 = r2 + eps;
o2() = Surface In BoundingBox{-ex - ext2, -ext2, ez - ext2, -ex + ext2, ext2, ez + ext2};
If (#inlet() != 1 || #o1() != 1 || #o2() != 1)
  Error("bifurcation.geo: found %g inlet, %g outlet_1, %g outlet_2 surfaces (want one each): check R, rd, Ld, ang", #inlet(), #o1(), #o2());
EndIf
wall() = Abs(Boundary{ Volume{v(0)}; });
wall() -= {inlet(), o1(), o2()};
Physical Volume("fluid") = {v(0)};
Physical Surface("inlet") = {inlet()};
Physical Surface("outlet_1") = {o1()};
Physical Surface("outlet_2") = {o2()};
Physical Surface("wall") = {wall()};
Mesh.MeshSizeMin = lc;
Mesh.MeshSizeMax = lc;
