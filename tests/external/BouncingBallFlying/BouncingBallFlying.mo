// Source: OpenModelica/OpenModelica, testsuite/simulation/libraries/3rdParty/MathematicalAspects/BouncingBall2.mo
// Licence: OSMC Public License 1.8 / GPL 3 / AGPL 3 (OpenModelica's OSMC-PL, as the repository states it)
// Changes: class renamed BouncingBallFlying; `import Modelica.Units.SI` replaced by three local
// stand-in types SI_Acceleration/SI_Position/SI_Velocity (Real with the unit); experiment
// annotation added. Equations unchanged.
model BouncingBallFlying
  type SI_Acceleration = Real(unit="m/s2");
  type SI_Position = Real(unit="m");
  type SI_Velocity = Real(unit="m/s");
  parameter Real e=0.7 "coefficient of restitution";
  parameter SI_Acceleration g=9.81 "gravity acceleration";
  SI_Position h(start=1) "height of ball";
  SI_Velocity v "velocity of ball";
  Boolean flying(start=true) "true, if ball is flying";
  Boolean impact;
  SI_Velocity v_new;
equation
  der(h) = v;
  der(v) = if flying then -g else 0;

  impact = h < 0;
  when {impact,h < 0 and v < 0} then
    v_new = if edge(impact) then -e*pre(v) else 0;
    flying = v_new > 0;
    reinit(v, v_new);
  end when;
  annotation(experiment(StopTime = 2));
end BouncingBallFlying;
