// Straight arterial wall for the solid benchmark: inner radius 2 mm, wall 0.4 mm, length 40 mm,
// hexahedra, nr elements through the wall, nt around, nz along (gmsh -setnumber). With the defaults
// (2, 48, 81): 11,808 nodes and 7,776 elements, the size of the seed's wall mesh (11,808 / 7,808).
// Groups: volume "wall"; surfaces "inner", "outer", "inlet_ring" (z = 0), "outlet_ring" (z = L).
DefineConstant[ nr = 2, nt = 48, nz = 81 ];
a = 2e-3; b = 2.4e-3; L = 40e-3;
Point(1) = {0, 0, 0};
For k In {0:3}
  Point(10 + k) = {a * Cos(k * Pi / 2), a * Sin(k * Pi / 2), 0};
  Point(20 + k) = {b * Cos(k * Pi / 2), b * Sin(k * Pi / 2), 0};
EndFor
For k In {0:3}
  Circle(10 + k) = {10 + k, 1, 10 + (k + 1) % 4};
  Circle(20 + k) = {20 + k, 1, 20 + (k + 1) % 4};
  Line(30 + k) = {10 + k, 20 + k};
EndFor
For k In {0:3}
  Curve Loop(40 + k) = {30 + k, 20 + k, -(30 + (k + 1) % 4), -(10 + k)};
  Plane Surface(40 + k) = {40 + k};
  Transfinite Curve{10 + k, 20 + k} = nt / 4 + 1;
  Transfinite Curve{30 + k} = nr + 1;
  Transfinite Surface{40 + k};
  Recombine Surface{40 + k};
EndFor
out[] = Extrude{0, 0, L}{ Surface{40:43}; Layers{nz}; Recombine; };
// each extruded quarter: out[6k] top, out[6k+1] volume, out[6k+2..5] sides from the loop's curves
Physical Volume("wall") = {out[1], out[7], out[13], out[19]};
Physical Surface("inlet_ring") = {40:43};
Physical Surface("outlet_ring") = {out[0], out[6], out[12], out[18]};
Physical Surface("outer") = {out[3], out[9], out[15], out[21]};
Physical Surface("inner") = {out[5], out[11], out[17], out[23]};
