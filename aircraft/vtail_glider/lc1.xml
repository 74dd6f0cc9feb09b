<?xml version="1.0"?>
<!-- Launch condition LC1 of Din et al. (2022), Sec. 3: 35500 ft, Mach 0.85, alpha 0 deg.
     Level launch (gamma 0) heading north over sea-level terrain at 0 N, 0 E. -->
<initialize name="lc1">
  <latitude unit="DEG"> 0.0 </latitude>
  <longitude unit="DEG"> 0.0 </longitude>
  <elevation unit="FT"> 0.0 </elevation>
  <altitudeMSL unit="FT"> 35500 </altitudeMSL>
  <psi unit="DEG"> 0.0 </psi>
  <phi unit="DEG"> 0.0 </phi>
  <beta unit="DEG"> 0.0 </beta>
  <gamma unit="DEG"> 0.0 </gamma>
  <alpha unit="DEG"> 0 </alpha>
  <mach> 0.85 </mach>
</initialize>
