within CableRobots.Examples;
model CABLARHold "CABLAR holding its start pose: the winches keep the unstretched start lengths"
  extends CableRobots.Robots.CABLAR;
  annotation(experiment(StopTime = 2, Tolerance = 1e-6, Interval = 0.01),
    Documentation(info = "<html><p>With constant commands lCmd = l0 the platform settles under gravity by the
cables' elastic stretch. The trajectory of the paper's Table 4 is driven from Python
(<code>cablerobots cablar</code>), which computes the feed-forward winch commands.</p></html>"));
end CABLARHold;
