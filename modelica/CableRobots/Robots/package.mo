within CableRobots;
package Robots "Complete cable-driven parallel robots"
  annotation(Documentation(info = "<html><p>CABLAR, the planar eight-cable robot of the paper (Tables 1 and 2).</p></html>"));
end Robots;
