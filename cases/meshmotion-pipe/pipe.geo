// A straight pipe along z (radius R, length L) for the mesh-motion tests and cases: elements of size
// hwall at the wall growing to h at the axis, as an arterial mesh that resolves the wall layer.
// Physical groups: fluid (volume), wall, inlet (z = 0), outlet (z = L).
//   gmsh -3 -format msh41 pipe.geo -o pipe.msh                      tetrahedra
//   gmsh -3 -format msh41 -setnumber hex 1 pipe.geo -o pipe-hex.msh hexahedra (extruded quads)
// Other parameters: -setnumber R, L, h, hwall (metres).
If (!Exists(R))
  R = 2e-3;
EndIf
If (!Exists(L))
  L = 20e-3;
EndIf
If (!Exists(h))
  h = 0.6e-3;
EndIf
If (!Exists(hwall))
  hwall = h / 3;
EndIf
If (!Exists(hex))
  hex = 0;
EndIf
SetFactory("OpenCASCADE");
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Disk(1) = {0, 0, 0, R, R};
If (hex)
  Mesh.RecombineAll = 1;
  Mesh.RecombinationAlgorithm = 2;
  Mesh.SubdivisionAlgorithm = 1;
  out[] = Extrude {0, 0, L} { Surface{1}; Layers{Round(L / h)}; Recombine; };
Else
  out[] = Extrude {0, 0, L} { Surface{1}; };
EndIf
// out[0]: the outlet surface, out[1]: the volume, out[2..]: the lateral surfaces
Physical Volume("fluid") = {out[1]};
Physical Surface("inlet") = {1};
Physical Surface("outlet") = {out[0]};
Physical Surface("wall") = {out[{2:#out[]-1}]};
// size: hwall at the wall (r = R), growing linearly to h at r = R/2 and inside
Field[3] = MathEval;
Field[3].F = Sprintf("%g + (%g - %g) * Min(1, 2 * (%g - Sqrt(x*x + y*y)) / %g)", hwall, h, hwall, R, R);
Background Field = 3;
