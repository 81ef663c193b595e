// A hysteresis thermostat on a first-order plant: heater on below TLow, off above THigh
// (when/elsewhen on a Boolean), and a setpoint change at a time event.
model Thermostat "Two-point controller with hysteresis"
  parameter Real tau = 1 "Time constant of the plant";
  parameter Real TLow = 0.4 "Heater switches on below";
  parameter Real THigh = 0.6 "Heater switches off above";
  parameter Real tStep = 3 "Time of the setpoint step";
  Real T(start = 0, fixed = true) "Temperature";
  Real TMax "Full-power temperature";
  output Boolean on(start = true) "Heater on";
  output Integer switches(start = 0) "Switchings so far";
  output Real tSwitch(start = 0) "Time of the last switching";
equation
  TMax = if time >= tStep then 2 else 1;
  tau*der(T) = (if on then TMax else 0) - T;
  when T > THigh then
    on = false;
  elsewhen T < TLow then
    on = true;
  end when;
  when change(on) then
    switches = pre(switches) + 1;
    tSwitch = time;
  end when;
  annotation(experiment(StopTime = 5));
end Thermostat;
