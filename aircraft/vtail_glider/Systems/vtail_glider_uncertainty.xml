<?xml version="1.0"?>
<!-- Model error: factors on the generated aerodynamics (vtail_glider.xml's <aerodynamics> multiplies each
     term by the one named here; glider_rl.dynamics.aero.scale_property), all 1 for the nominal aircraft.
     glider_rl.sim.uncertainty draws them per episode (AERO.md, "Uncertainty"); the stock scripts leave
     them at 1, so they fly the nominal aircraft. -->
<system name="vtail_glider_uncertainty">
  <property value="1">uncertainty/cl-scale</property>        <!-- lift at neutral fins, CL(alpha, M) -->
  <property value="1">uncertainty/cd-scale</property>        <!-- every drag term -->
  <property value="1">uncertainty/cm-scale</property>        <!-- static pitching moment, Cm(alpha, M) -->
  <property value="1">uncertainty/damping-scale</property>   <!-- rate derivatives CLq, Cmq, CYp, CYr, Clp, Clr, Cnp, Cnr -->
  <property value="1">uncertainty/rcf-effectiveness</property> <!-- every force and moment of the right fin -->
  <property value="1">uncertainty/lcf-effectiveness</property> <!-- every force and moment of the left fin -->
</system>
