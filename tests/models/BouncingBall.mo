// A ball bouncing on the ground (restitution coefficient e): state events, when/reinit, pre,
// an Integer counter and discrete Reals recording the bounce times and the apex heights.
model BouncingBall "Ball dropped from h0 onto the ground"
  parameter Real e = 0.8 "Coefficient of restitution";
  parameter Real g = 9.81 "Gravity";
  parameter Real h0 = 1 "Drop height";
  Real h(start = h0, fixed = true) "Height";
  Real v(start = 0, fixed = true) "Velocity";
  output Integer bounces(start = 0) "Bounces so far";
  output Real tBounce(start = 0) "Time of the last bounce";
  output Real hApex(start = h0) "Height of the last apex";
  output Real vImpact(start = 0) "Velocity before the last bounce";
equation
  der(h) = v;
  der(v) = -g;
  when h <= 0 then
    reinit(v, -e*pre(v));
    bounces = pre(bounces) + 1;
    tBounce = time;
    vImpact = pre(v);
  end when;
  when v <= 0 then
    hApex = h;
  end when;
  annotation(experiment(StopTime = 3));
end BouncingBall;
