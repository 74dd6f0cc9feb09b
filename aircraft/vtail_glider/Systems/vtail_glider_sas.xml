<?xml version="1.0"?>
<!-- Stability augmentation for stock-jsbsim runs of the vtail_glider (scripts/*.xml).
     Off unless sas/engaged = 1; the Python env and the controllers leave it off.
     Pitch: alpha hold (PI on alpha error plus pitch-rate damping) to sas/alpha-ref-deg.
     Lateral (differential fin): wing leveller with sideslip and rate feedback (gains below).
     Signs: positive sas/pitch-norm pitches the nose down; positive sas/yaw-norm rolls and
     yaws to the left (see the fin convention in vtail_glider.xml). -->
<system name="vtail_glider_sas">
  <property value="0">sas/engaged</property>
  <property value="4.0">sas/alpha-ref-deg</property>
  <channel name="SAS pitch">
    <summer name="sas/alpha-error-deg">
      <input>aero/alpha-deg</input>
      <input>-sas/alpha-ref-deg</input>
    </summer>
    <!-- Gated before the PI so that a disengaged SAS keeps an empty integrator. -->
    <pure_gain name="sas/alpha-error-gated">
      <input>sas/alpha-error-deg</input>
      <gain>sas/engaged</gain>
    </pure_gain>
    <pid name="sas/alpha-pi">
      <input>sas/alpha-error-gated</input>
      <kp> 0.02 </kp>
      <ki> 0.005 </ki>
      <kd> 0.0 </kd>
    </pid>
    <pure_gain name="sas/q-damp">
      <input>velocities/q-rad_sec</input>
      <gain> 0.5 </gain>
    </pure_gain>
    <summer name="sas/pitch-sum">
      <input>sas/alpha-pi</input>
      <input>sas/q-damp</input>
    </summer>
    <pure_gain name="sas/pitch-norm">
      <input>sas/pitch-sum</input>
      <gain>sas/engaged</gain>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </pure_gain>
  </channel>
  <!-- Lateral gains: an LQR (python-control) on the LC2 lateral linear model [beta, p, r, phi]
       with Bryson weights (10 ft/s, 0.2 rad/s, 0.1 rad/s, 0.1 rad; 0.2 command), rounded.
       Differential fin rolls far more than it yaws (Ixx is 1/17 of Izz), so the law is a
       roll-attitude loop with sideslip feedback; yaw-rate feedback enters with negative sign. -->
  <channel name="SAS lateral">
    <pure_gain name="sas/beta-term">
      <input>aero/beta-rad</input>
      <gain> -12.0 </gain>
    </pure_gain>
    <pure_gain name="sas/phi-term">
      <input>attitude/phi-rad</input>
      <gain> 2.2 </gain>
    </pure_gain>
    <pure_gain name="sas/p-term">
      <input>velocities/p-rad_sec</input>
      <gain> 2.3 </gain>
    </pure_gain>
    <pure_gain name="sas/r-term">
      <input>velocities/r-rad_sec</input>
      <gain> -4.1 </gain>
    </pure_gain>
    <summer name="sas/lateral-sum">
      <input>sas/beta-term</input>
      <input>sas/phi-term</input>
      <input>sas/p-term</input>
      <input>sas/r-term</input>
    </summer>
    <pure_gain name="sas/yaw-norm">
      <input>sas/lateral-sum</input>
      <gain>sas/engaged</gain>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </pure_gain>
  </channel>
</system>
