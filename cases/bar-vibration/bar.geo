// Clamped-free bar for the axial free-vibration test: length L = 0.1 m along x, square section
// 0.01 m x 0.01 m, nx hexahedra along the bar and ny x ny across it (gmsh -setnumber nx N -setnumber
// ny M; the committed bar.msh: 20 and 1). Groups: volume "wall", surfaces "clamped" (x = 0) and
// "free" (x = L).
DefineConstant[ nx = 20, ny = 1 ];
L = 0.1; w = 0.01;
Point(1) = {0, 0, 0}; Point(2) = {0, w, 0}; Point(3) = {0, w, w}; Point(4) = {0, 0, w};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve{1, 2, 3, 4} = ny + 1;
Transfinite Surface{1};
Recombine Surface{1};
out[] = Extrude{L, 0, 0}{ Surface{1}; Layers{nx}; Recombine; };
Physical Volume("wall") = {out[1]};
Physical Surface("clamped") = {1};
Physical Surface("free") = {out[0]};
