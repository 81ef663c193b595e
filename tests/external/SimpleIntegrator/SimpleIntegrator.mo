// Source: OpenModelica/OpenModelica, Examples/SimpleIntegrator.mo
// Licence: AGPL-3.0 or OSMC Public License 1.8 (OpenModelica's dual licence)
// Changes: none.
// A simple integrator example.
//

model SimpleIntegrator
  Real u = 1.0;
  Real x(start = 2.0);
equation
  der(x) = u;
end SimpleIntegrator;
