// An L-shaped boom (docs/visualization.md, tests/vis/test_vtk_elements.py): a beam leg along z
// from the root hinge at the origin to the foot of the common edge of two shell panels that
// meet at a right angle, an angle section: panel A in the plane y = 0 (quadrangles), panel B
// in the plane x = 0 (triangles). A sensor off the panels, tied rigidly to a corner, carries a
// point mass. Units: m.
h = 0.8; t = 2.0; a = 0.2; b = 0.5;

Point(1) = {0, 0, 0}; Point(2) = {0, 0, h};        // the leg, root to foot
Point(3) = {-a, 0, h}; Point(4) = {0, 0, t};        // panel A: its outer edge, the top of
Point(5) = {-a, 0, t};                               //   the common edge 2-4
Point(7) = {0, b, h}; Point(8) = {0, b, t};         // panel B: its outer edge
Point(9) = {-a, -0.1, t};                            // the sensor

Line(1) = {1, 2};                                    // leg
Line(2) = {2, 4};                                    // the common edge
Line(3) = {4, 5}; Line(4) = {5, 3}; Line(5) = {3, 2};
Line(7) = {2, 7}; Line(8) = {7, 8}; Line(9) = {8, 4};
Curve Loop(1) = {2, 3, 4, 5}; Plane Surface(1) = {1};
Curve Loop(2) = {7, 8, 9, -2}; Plane Surface(2) = {2};
Transfinite Curve{1} = 5;
Recombine Surface{1};

Physical Point("root") = {1};
Physical Curve("leg") = {1};
Physical Surface("panel_a") = {1};
Physical Surface("panel_b") = {2};
Physical Point("corner") = {5};
Physical Point("sensor") = {9};
Physical Point("tip") = {8};
