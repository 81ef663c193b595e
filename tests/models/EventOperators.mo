// Time events, edge/change/initial/pre and a state event of an algebraic variable.
model EventOperators "Event operators with exact answers"
  parameter Real t0 = 0.5 "Start of the ramp";
  Real x(start = 0, fixed = true) "max(0, time - t0)";
  Real y "2*x";
  output Boolean late(start = false) "time >= 0.75";
  output Integer edges(start = 0) "Rising edges of late";
  output Integer changes(start = 0) "Changes of late";
  output Real tInit(start = -1) "Time of initial()";
  output Real tLate(start = -1) "Time late rose";
  output Real tHigh(start = -1) "Time y exceeded 0.2";
  output Real xAtHigh(start = -1) "x when y exceeded 0.2";
equation
  der(x) = if time >= t0 then 1 else 0;
  y = 2*x;
  late = time >= 0.75;
  when edge(late) then
    edges = pre(edges) + 1;
    tLate = time;
  end when;
  when change(late) then
    changes = pre(changes) + 1;
  end when;
  when initial() then
    tInit = time;
  end when;
  when y > 0.2 then
    tHigh = time;
    xAtHigh = x;
  end when;
  annotation(experiment(StopTime = 1));
end EventOperators;
