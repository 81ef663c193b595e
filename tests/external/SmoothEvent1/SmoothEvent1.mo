// Source: OpenModelica/OpenModelica, testsuite/simulation/libraries/3rdParty/MathematicalAspects/SmoothEvent1.mo
// Licence: OSMC Public License 1.8 / GPL 3 / AGPL 3 (OpenModelica's OSMC-PL, as the repository states it)
// Changes: Modelica.Constants.pi replaced by its value (a local constant); experiment annotation
// added. Equations unchanged.
model SmoothEvent1
  Real u;
  Real v;
protected
  constant Real pi=3.14159265358979323846;
equation
  v = time;
  u = if v<pi/2 then cos(time) else pi/2-time;
  annotation(experiment(StopTime = 3));
end SmoothEvent1;
