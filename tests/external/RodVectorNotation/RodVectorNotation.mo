// Source: mtiller/ModelicaBook, ModelicaByExample/ArrayEquations/HeatTransfer/Rod_VectorNotation.mo
// Licence: MIT (the ModelicaByExample library, see LICENSE.md of mtiller/ModelicaBook)
// Changes: class renamed RodVectorNotation inside a package that also holds a stand-in for
//   Modelica.Math.asin (asin(u) = 2 atan(u / (1 + sqrt(1 - u^2)))). Equations unchanged.
package RodVectorNotation
  package Modelica
    package Math
      function asin "Stand-in for Modelica.Math.asin"
        input Real u;
        output Real y;
      algorithm
        y := 2*atan(u/(1 + sqrt(1 - u^2)));
      end asin;
    end Math;
  end Modelica;

  model RodVectorNotation
    "Modeling heat conduction in a rod using vector notation"
    type Temperature=Real(unit="K", min=0);
    type ConvectionCoefficient=Real(unit="W/K", min=0);
    type ConductionCoefficient=Real(unit="W.m-1.K-1", min=0);
    type Mass=Real(unit="kg", min=0);
    type SpecificHeat=Real(unit="J/(K.kg)", min=0);
    type Density=Real(unit="kg/m3", min=0);
    type Area=Real(unit="m2");
    type Volume=Real(unit="m3");
    type Length=Real(unit="m", min=0);
    type Radius=Real(unit="m", min=0);

    constant Real pi = 2*Modelica.Math.asin(1.0);

    parameter Integer n=10;
    parameter Length L=1.0;
    parameter Radius R=0.1;
    parameter Density rho=2.0;
    parameter ConvectionCoefficient h=2.0;
    parameter ConductionCoefficient k=10;
    parameter SpecificHeat C=10.0;
    parameter Temperature Tamb=300 "Ambient temperature";

    parameter Area A = pi*R^2;
    parameter Volume V = A*L/n;

    Temperature T[n];
  initial equation
    T = linspace(200,300,n);
  equation
    rho*V*C*der(T[1]) = -h*(T[1]-Tamb)-k*(L/n)*(T[1]-T[2]);
    rho*V*C*der(T[2:n-1]) = -k*(L/n)*(T[2:n-1]-T[1:n-2])-k*(L/n)*(T[2:n-1]-T[3:n]);
    rho*V*C*der(T[end]) = -h*(T[end]-Tamb)-k*(L/n)*(T[end]-T[end-1]);
  end RodVectorNotation;
end RodVectorNotation;
