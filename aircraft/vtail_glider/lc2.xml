<?xml version="1.0"?>
<!-- Launch condition LC2 of Din et al. (2022), Sec. 3: 35000 ft, Mach 0.70, alpha 2 deg.
     Level launch (gamma 0) heading north over sea-level terrain at 0 N, 0 E. -->
<initialize name="lc2">
  <latitude unit="DEG"> 0.0 </latitude>
  <longitude unit="DEG"> 0.0 </longitude>
  <elevation unit="FT"> 0.0 </elevation>
  <altitudeMSL unit="FT"> 35000 </altitudeMSL>
  <psi unit="DEG"> 0.0 </psi>
  <phi unit="DEG"> 0.0 </phi>
  <beta unit="DEG"> 0.0 </beta>
  <gamma unit="DEG"> 0.0 </gamma>
  <alpha unit="DEG"> 2 </alpha>
  <mach> 0.70 </mach>
</initialize>
