// A vessel and its wall swept along a centreline of straight pieces and circular arcs: one gmsh
// model, meshed once, saved as two files (the fluid mesh and the wall mesh), so that the nodes of the
// fluid's "wall" group and of the solid's "interface" group are the same points, bit for bit.
//
// Included by a case script (cases/pulse-tube/pulse-tube.geo, cases/ica/ica.geo), which sets first:
//   R, hw            lumen radius, wall thickness (metres)
//   hex              1: structured hexahedra (transfinite O-grid section, extruded layers, recombined);
//                    0: unstructured tetrahedra (Delaunay) on the same geometry
//   n                elements on a quarter of the circumference (hex; in tet mode it sets lc_wall)
//   nrf, grf         hex: radial elements from the core square to the lumen wall, and their
//                    progression (< 1: finer towards the wall)
//   nrw              hex: elements through the wall
//   dz               hex: axial element length (the layers of each piece: Round(length / dz))
//   lc_wall, lc_core tet: element size at the lumen wall and in the wall, and on the axis
//   nseg, seg_type[] (0: straight, 1: arc), seg_len[] (straight: length; arc: centreline radius),
//   seg_angle[] (arc: bend angle), seg_roll[] (arc: direction of the bend around the tangent,
//   from the frame's N axis towards its B axis), in radians. The path starts at the origin with
//   tangent T = +z, N = +x, B = +y; the frame is carried along each arc by the same rotation.
//   fluid_file, solid_file, msh22 (1: MSH 2.2, 0: MSH 4.1)
//
// The section is an O-grid: a core square (half-diagonal 0.55 R) and four blocks to the lumen circle
// (the lumen), then four blocks to the outer circle (the wall), all four-sided, all oriented with
// their normal along T. One Extrude of all nine surfaces per piece extrudes each shared curve once,
// so the lumen-wall interface surfaces belong to both volumes (the built-in kernel's extrusion:
// out[] holds per surface its top, its volume, then the laterals in the order of its curve loop).
//
// Groups. Fluid file: volume "fluid"; surfaces "inlet" (first section), "outlet" (last section),
// "wall" (lumen surface). Solid file: volume "solid"; surfaces "interface" (the same surfaces as
// the fluid's "wall"), "outer", "fixed_inlet" and "fixed_outlet" (the wall's end rings).

Mesh.MshFileVersion = (msh22 == 1) ? 2.2 : 4.1;
Mesh.Binary = 0;
Mesh.SaveAll = 0;
Mesh.ElementOrder = 1;
Geometry.ExtrudeReturnLateralEntities = 1;

s = 0.55 * R;
Ro = R + hw;
Point(1) = {0, 0, 0, lc_core};
For k In {0:3}
  ak = Pi / 4 + k * Pi / 2;
  Point(10 + k) = {s * Cos(ak), s * Sin(ak), 0, lc_core};
  Point(20 + k) = {R * Cos(ak), R * Sin(ak), 0, lc_wall};
  Point(30 + k) = {Ro * Cos(ak), Ro * Sin(ak), 0, lc_wall};
EndFor
For k In {0:3}
  k1 = (k + 1) % 4;
  Line(10 + k) = {10 + k, 10 + k1};      // core side
  Line(20 + k) = {10 + k, 20 + k};       // core corner to lumen circle
  Circle(30 + k) = {20 + k, 1, 20 + k1}; // lumen circle
  Line(40 + k) = {20 + k, 30 + k};       // through the wall
  Circle(50 + k) = {30 + k, 1, 30 + k1}; // outer circle
EndFor
Curve Loop(1) = {10, 11, 12, 13};
Plane Surface(1) = {1};
For k In {0:3}
  k1 = (k + 1) % 4;
  Curve Loop(10 + k) = {20 + k, 30 + k, -(20 + k1), -(10 + k)};
  Plane Surface(10 + k) = {10 + k};
  Curve Loop(20 + k) = {40 + k, 50 + k, -(40 + k1), -(30 + k)};
  Plane Surface(20 + k) = {20 + k};
EndFor
If (hex == 1)
  Transfinite Curve{10:13, 30:33, 50:53} = n + 1;
  Transfinite Curve{20:23} = nrf + 1 Using Progression grf;
  Transfinite Curve{40:43} = nrw + 1;
  Transfinite Surface{1, 10:13, 20:23};
  Recombine Surface{1, 10:13, 20:23};
EndIf

sec[] = {1, 10, 11, 12, 13, 20, 21, 22, 23}; // lumen: sec[0..4], wall: sec[5..8]
sec0[] = sec[];
F[] = {};
S[] = {};
IFACE[] = {};
OUTER[] = {};
px = 0; py = 0; pz = 0;
tx = 0; ty = 0; tz = 1;
nx = 1; ny = 0; nz = 0;
bx = 0; by = 1; bz = 0;
path_length = 0;

// (vx, vy, vz) rotated about the unit axis (ax, ay, az) by th (Rodrigues) -> (rx, ry, rz)
Macro RotateVector
  cth = Cos(th); sth = Sin(th);
  adv = ax * vx + ay * vy + az * vz;
  rx = vx * cth + (ay * vz - az * vy) * sth + ax * adv * (1 - cth);
  ry = vy * cth + (az * vx - ax * vz) * sth + ay * adv * (1 - cth);
  rz = vz * cth + (ax * vy - ay * vx) * sth + az * adv * (1 - cth);
Return

// out[] of one extrusion -> volumes, groups, next section
Macro CollectPiece
  For i In {0:8}
    If (i < 5)
      F[] += out[6 * i + 1];
    Else
      S[] += out[6 * i + 1];
      OUTER[] += out[6 * i + 3];
      IFACE[] += out[6 * i + 5];
    EndIf
    sec[i] = out[6 * i];
  EndFor
Return

For iseg In {0:nseg - 1}
  If (seg_type[iseg] == 0)
    len = seg_len[iseg];
    nl = Round(len / dz);
    If (nl < 1)
      nl = 1;
    EndIf
    If (hex == 1)
      out[] = Extrude {tx * len, ty * len, tz * len} { Surface{sec[]}; Layers{nl}; Recombine; };
    Else
      out[] = Extrude {tx * len, ty * len, tz * len} { Surface{sec[]}; };
    EndIf
    Call CollectPiece;
    px += tx * len; py += ty * len; pz += tz * len;
    path_length += len;
  Else
    rb = seg_len[iseg];
    // bend direction D and rotation axis A = T x D
    dx = Cos(seg_roll[iseg]) * nx + Sin(seg_roll[iseg]) * bx;
    dy = Cos(seg_roll[iseg]) * ny + Sin(seg_roll[iseg]) * by;
    dz_ = Cos(seg_roll[iseg]) * nz + Sin(seg_roll[iseg]) * bz;
    ax = ty * dz_ - tz * dy;
    ay = tz * dx - tx * dz_;
    az = tx * dy - ty * dx;
    cx = px + rb * dx; cy = py + rb * dy; cz = pz + rb * dz_;
    // pieces of at most 90 degrees (the built-in kernel's arcs must stay below 180)
    nsub = Ceil(seg_angle[iseg] / (Pi / 2) - 1e-9);
    th = seg_angle[iseg] / nsub;
    nl = Round(rb * th / dz);
    If (nl < 1)
      nl = 1;
    EndIf
    For isub In {1:nsub}
      If (hex == 1)
        out[] = Extrude { {ax, ay, az}, {cx, cy, cz}, th } { Surface{sec[]}; Layers{nl}; Recombine; };
      Else
        out[] = Extrude { {ax, ay, az}, {cx, cy, cz}, th } { Surface{sec[]}; };
      EndIf
      Call CollectPiece;
      vx = px - cx; vy = py - cy; vz = pz - cz;
      Call RotateVector;
      px = cx + rx; py = cy + ry; pz = cz + rz;
      vx = tx; vy = ty; vz = tz;
      Call RotateVector;
      tx = rx; ty = ry; tz = rz;
      vx = nx; vy = ny; vz = nz;
      Call RotateVector;
      nx = rx; ny = ry; nz = rz;
      vx = bx; vy = by; vz = bz;
      Call RotateVector;
      bx = rx; by = ry; bz = rz;
    EndFor
    path_length += rb * seg_angle[iseg];
  EndIf
EndFor
Printf("vessel: centreline length %.6g m, outlet centre (%.9g, %.9g, %.9g), outlet normal (%.9g, %.9g, %.9g)",
       path_length, px, py, pz, tx, ty, tz);

Mesh 3;

Physical Volume("fluid") = {F[]};
Physical Surface("inlet") = {sec0[{0:4}]};
Physical Surface("outlet") = {sec[{0:4}]};
Physical Surface("wall") = {IFACE[]};
Save Str(fluid_file);
Delete Physicals;
Physical Volume("solid") = {S[]};
Physical Surface("interface") = {IFACE[]};
Physical Surface("outer") = {OUTER[]};
Physical Surface("fixed_inlet") = {sec0[{5:8}]};
Physical Surface("fixed_outlet") = {sec[{5:8}]};
Save Str(solid_file);
