// Source: mtiller/ModelicaBook, ModelicaByExample/Functions/Polynomials/Differentiation1.mo
//   and Polynomial.mo (read from the copy wilsonify/ModelicaByExample, mbe/c04Functions/Polynomials/)
// Licence: MIT (the ModelicaByExample library, see LICENSE.md of mtiller/ModelicaBook)
// Changes: model and function gathered in one package. Equations unchanged.
package Differentiation
  function Polynomial "Create a generic polynomial from coefficients"
    input Real x     "Independent variable";
    input Real c[:]  "Polynomial coefficients";
    output Real y    "Computed polynomial value";
  protected
    Integer n = size(c,1);
  algorithm
    y := c[1];
    for i in 2:n loop
      y := y*x + c[i];
    end for;
  end Polynomial;

  model Differentiation1 "Model that differentiates a function"
    Real yf;
    Real yp;
    Real d_yf;
    Real d_yp;
  equation
    yf = Polynomial(time, {1, -2, 2});
    yp = time^2-2*time+2;
    d_yf = der(yf); // How to compute?
    d_yp = der(yp);
  end Differentiation1;
end Differentiation;
