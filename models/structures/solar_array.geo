// Deployable solar array (flexmb example, docs/fe_modal.md §11): a yoke of CFRP tubes and
// three honeycomb panels in the plane y = 0, deployed along +z from the root hinge at the
// origin. Yoke: a 0.6 m arm along z and a 1.6 m cross bar at z = 0.6. Panels 1.6 m (x) by
// 1.0 m (z), hinged about x at z = 0.6, 1.6 and 2.6: each panel edge at a hinge is tied
// rigidly to a point on the hinge axis, and coincident points are joined by the hinge
// springs of the structure file (solar_array.yaml). Units: m.
w = 1.6; a = 1.0; z0 = 0.6;

// yoke
Point(1) = {0, 0, 0}; Point(2) = {0, 0, z0}; Point(3) = {-w/2, 0, z0}; Point(4) = {w/2, 0, z0};
Line(1) = {1, 2}; Line(2) = {3, 2}; Line(3) = {2, 4};
Transfinite Curve{1} = 7; Transfinite Curve{2, 3} = 9;

// panels: corners 10 i + 11 .. 14, edges 10 i + 11 (start), 12, 13 (end), 14
For i In {0:2}
  zs = z0 + i * a; ze = zs + a; b = 10 * i + 10;
  Point(b + 1) = {-w/2, 0, zs}; Point(b + 2) = {w/2, 0, zs};
  Point(b + 3) = {w/2, 0, ze}; Point(b + 4) = {-w/2, 0, ze};
  Line(b + 1) = {b + 1, b + 2}; Line(b + 2) = {b + 2, b + 3};
  Line(b + 3) = {b + 3, b + 4}; Line(b + 4) = {b + 4, b + 1};
  Curve Loop(b + 1) = {b + 1, b + 2, b + 3, b + 4}; Plane Surface(b + 1) = {b + 1};
  Transfinite Curve{b + 1, b + 3} = 17; Transfinite Curve{b + 2, b + 4} = 11;
  Transfinite Surface{b + 1}; Recombine Surface{b + 1};
EndFor

// hinge axis points: the panel side of each hinge (the yoke side of the first is point 2)
Point(101) = {0, 0, z0}; Point(102) = {0, 0, z0 + a}; Point(103) = {0, 0, z0 + a};
Point(104) = {0, 0, z0 + 2 * a}; Point(105) = {0, 0, z0 + 2 * a};

Physical Point("root") = {1};
Physical Curve("yoke") = {1, 2, 3};
Physical Surface("panels") = {11, 21, 31};
Physical Curve("p1_start") = {11}; Physical Curve("p1_end") = {13};
Physical Curve("p2_start") = {21}; Physical Curve("p2_end") = {23};
Physical Curve("p3_start") = {31};
Physical Point("h1_yoke") = {2}; Physical Point("h1_panel") = {101};
Physical Point("h2_p1") = {102}; Physical Point("h2_p2") = {103};
Physical Point("h3_p2") = {104}; Physical Point("h3_p3") = {105};
Physical Point("tip") = {33};
