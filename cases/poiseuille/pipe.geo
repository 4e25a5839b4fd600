// A straight circular pipe along +z, in metres: radius R, length L, inlet at z = 0, outlet at z = L.
// O-grid cross-section (a square core and four curved blocks), so that hexahedra and tetrahedra
// come from the same script. Parameters (gmsh -setnumber NAME VALUE):
//   hex (1: structured hexahedra, 0: unstructured tetrahedra, 2: layered tetrahedra on the nodes of 1),
//   n (elements along a quarter of the circumference), nr (elements from the core to the wall),
//   nz (elements along the axis, hex 1, 2),
//   R, L, grading (of the radial elements towards the wall, hex 1, 2; 1 = uniform).
// Physical groups: volume "fluid"; surfaces "inlet" (z = 0), "outlet" (z = L), "wall" (r = R).
DefineConstant[ hex = 0, n = 6, nr = 3, nz = 24, R = 2e-3, L = 12e-3, grading = 1 ];
s = 0.55 * R;            // half-diagonal of the square core
lc = Pi * R / 2 / n;     // element size on the circumference (tetrahedra)
Point(9) = {0, 0, 0, lc};
For k In {0:3}
  a = Pi / 4 + k * Pi / 2;
  Point(1 + k) = {s * Cos(a), s * Sin(a), 0, lc};
  Point(5 + k) = {R * Cos(a), R * Sin(a), 0, lc};
EndFor
For k In {0:3}
  Line(1 + k) = {1 + k, 1 + (k + 1) % 4};
  Line(5 + k) = {1 + k, 5 + k};
  Circle(9 + k) = {5 + k, 9, 5 + (k + 1) % 4};
EndFor
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
For k In {0:3}
  Curve Loop(2 + k) = {1 + k, 5 + (k + 1) % 4, -(9 + k), -(5 + k)};
  Plane Surface(2 + k) = {2 + k};
EndFor
If (hex == 1)
  Transfinite Curve{1:4, 9:12} = n + 1;
  Transfinite Curve{5:8} = nr + 1 Using Progression grading;
  Transfinite Surface{1:5};
  Recombine Surface{1:5};
  out[] = Extrude{0, 0, L}{ Surface{1:5}; Layers{nz}; Recombine; };
ElseIf (hex == 2)
  // layered tetrahedra: the same structured O-grid, triangulated, extruded in nz layers (each prism
  // split into 3 tetrahedra): the nodes of hex 1, wall-normal layers of tetrahedra
  Transfinite Curve{1:4, 9:12} = n + 1;
  Transfinite Curve{5:8} = nr + 1 Using Progression grading;
  Transfinite Surface{1:5};
  out[] = Extrude{0, 0, L}{ Surface{1:5}; Layers{nz}; };
Else
  out[] = Extrude{0, 0, L}{ Surface{1:5}; };
EndIf
// groups by position: the extrusion's output order differs between the kernels' versions
eps = 1e-3 * R;
vols[] = Volume{:};
inlet[] = Surface In BoundingBox{-2 * R, -2 * R, -eps, 2 * R, 2 * R, eps};
outlet[] = Surface In BoundingBox{-2 * R, -2 * R, L - eps, 2 * R, 2 * R, L + eps};
wall[] = Abs(CombinedBoundary{ Volume{vols[]}; });
wall[] -= {inlet[], outlet[]};
Physical Surface("inlet") = {inlet[]};
Physical Surface("outlet") = {outlet[]};
Physical Surface("wall") = {wall[]};
Physical Volume("fluid") = {vols[]};
