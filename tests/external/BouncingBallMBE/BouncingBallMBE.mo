// Source: mtiller/ModelicaBook, ModelicaByExample/DiscreteBehavior/BouncingBall/BouncingBall.mo
// Licence: MIT (the ModelicaByExample library, see LICENSE.md of mtiller/ModelicaBook)
// Changes: `within` removed, class renamed BouncingBallMBE, experiment annotation added.
// Equations unchanged.
model BouncingBallMBE "The 'classic' bouncing ball model"
  type Height=Real(unit="m");
  type Velocity=Real(unit="m/s");
  parameter Real e=0.8 "Coefficient of restitution";
  parameter Height h0=1.0 "Initial height";
  Height h;
  Velocity v;
initial equation
  h = h0;
equation
  v = der(h);
  der(v) = -9.81;
  when h<0 then
    reinit(v, -e*pre(v));
  end when;
  annotation(experiment(StopTime = 3));
end BouncingBallMBE;
