// Lame thick-walled cylinder, a quarter of it (symmetry planes x = 0 and y = 0), in metres.
// Inner radius a = 2 mm, outer radius b = 2.5 mm, axial length = one element.
// Parameters (gmsh -setnumber NAME VALUE): hex (1: hexahedra, 0: tetrahedra), nr (elements
// through the wall). Physical groups: volume "wall"; surfaces "inner", "outer", "xsym" (x = 0),
// "ysym" (y = 0), "bottom" (z = 0), "top" (z = h).
DefineConstant[ hex = 1, nr = 2 ];
a = 2e-3; b = 2.5e-3;
h = (b - a) / nr;
nt = Ceil(Pi / 2 * (a + b) / 2 / h);
Point(1) = {0, 0, 0, h};
Point(2) = {a, 0, 0, h};
Point(3) = {b, 0, 0, h};
Point(4) = {0, b, 0, h};
Point(5) = {0, a, 0, h};
Line(1) = {2, 3};
Circle(2) = {3, 1, 4};
Line(3) = {4, 5};
Circle(4) = {5, 1, 2};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
If (hex == 1)
  Transfinite Curve{1, 3} = nr + 1;
  Transfinite Curve{2, 4} = nt + 1;
  Transfinite Surface{1};
  Recombine Surface{1};
  out[] = Extrude{0, 0, h}{ Surface{1}; Layers{1}; Recombine; };
Else
  out[] = Extrude{0, 0, h}{ Surface{1}; };
EndIf
// out[0] top, out[1] volume, out[2..5] sides from curves 1..4
Physical Volume("wall") = {out[1]};
Physical Surface("ysym") = {out[2]};
Physical Surface("outer") = {out[3]};
Physical Surface("xsym") = {out[4]};
Physical Surface("inner") = {out[5]};
Physical Surface("bottom") = {1};
Physical Surface("top") = {out[0]};
