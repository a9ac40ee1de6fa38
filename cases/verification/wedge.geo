// One-cell-thick 10-degree compression corner (wedge) for the supersonic Euler test:
// a flat wall from x = 0 to 0.5 m, then a 10-degree ramp to x = 1.5 m; domain height
// 1 m; thickness 0.05 m in z with one layer of hexahedra.
// Markers: inflow (x = 0), outflow (x = 1.5), top (y = 1), wall, symmetry (both z faces).
// Exact solution at M = 2.5: shock angle 31.85 deg, p2/p1 = 1.8639.
Mesh.MshFileVersion = 4.1;
If (!Exists(level)) level = 1; EndIf
n = 20 * level;                 // cells along the flat part and the height
ramp_angle = 10 * Pi / 180;
Point(1) = {0, 0, 0};
Point(2) = {0.5, 0, 0};
Point(3) = {1.5, Tan(ramp_angle), 0};
Point(4) = {1.5, 1, 0};
Point(5) = {0.5, 1, 0};
Point(6) = {0, 1, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 1};
Line(7) = {2, 5};
Curve Loop(1) = {1, 7, 5, 6};
Plane Surface(1) = {1};
Curve Loop(2) = {2, 3, 4, -7};
Plane Surface(2) = {2};
Transfinite Curve{1, 5} = n / 2 + 1;
Transfinite Curve{2, 4} = n + 1;
Transfinite Curve{3, 6, 7} = n + 1;
Transfinite Surface{1, 2};
Recombine Surface{1, 2};
out[] = Extrude {0, 0, 0.05} { Surface{1, 2}; Layers{1}; Recombine; };
// out: top of 1, volume of 1, sides along curves 1, 7, 5, 6; top of 2, volume of 2, sides 2, 3, 4, -7
Physical Volume("fluid") = {out[1], out[7]};
Physical Surface("wall") = {out[2], out[8]};
Physical Surface("inflow") = {out[5]};
Physical Surface("top") = {out[4], out[10]};
Physical Surface("outflow") = {out[9]};
Physical Surface("symmetry") = {1, 2, out[0], out[6]};
