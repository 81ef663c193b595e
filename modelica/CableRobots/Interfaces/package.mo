within CableRobots;
package Interfaces "Connectors"
  annotation(Documentation(info = "<html>
<p>A <code>Frame</code> is a point in space: its position (potential) and the force that acts
through it (flow, positive into the component). Velocities are carried beside frames in causal
connectors (<code>VelocityOutput</code> to <code>VelocityInput</code>) because dampers need the
velocity of points whose position is an algebraic variable.</p></html>"));
end Interfaces;
