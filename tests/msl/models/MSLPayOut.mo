model MSLPayOut "CableRobots' PayOut with its winch driven by Modelica Standard Library blocks"
  parameter Real vMax = 0.5 "Final winch speed (m/s)";
  CableRobots.Examples.PayOut payOut(nElm = 3) "Winch, cable and hanging load";
  Modelica.Blocks.Sources.Ramp speed(height = vMax, duration = 0.3, startTime = 0.4)
    "Winch speed: held, then a ramp to vMax";
  Modelica.Blocks.Continuous.Integrator paidOut(k = 1, y_start = 0)
    "Cable paid out: the integral of the speed";
  output Real l = payOut.l "Cable length";
  output Real m = payOut.m "Cable mass";
  output Real k = payOut.k "Cable stiffness";
equation
  connect(speed.y, paidOut.u);
  payOut.deltaCable = paidOut.y;
  payOut.deltaCableRate = speed.y;
  annotation(experiment(StopTime = 1.2));
end MSLPayOut;
