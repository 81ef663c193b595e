within CableRobots;
package Platforms "Moving platforms the cables pull on"
  annotation(Documentation(info = "<html><p>A 6-DOF rigid platform with attachment frames for the cables.</p></html>"));
end Platforms;
