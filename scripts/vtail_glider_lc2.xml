<?xml version="1.0"?>
<!-- Stock-JSBSim glide of the vtail_glider from LC2 to touchdown:
       jsbsim (root option: the repository root) scripts/vtail_glider_lc2.xml
     The stability augmentation (aircraft/vtail_glider/Systems/vtail_glider_sas.xml) holds
     alpha at sas/alpha-ref-deg, levels the wings and damps yaw; no project code is involved.
     Writes vtail_glider_lc2.csv (10 Hz) into the output directory. -->
<runscript name="vtail_glider LC2 glide">
  <use aircraft="vtail_glider" initialize="lc2"/>
  <run start="0.0" end="1500.0" dt="0.00833333333">
    <event name="Engage SAS">
      <condition> simulation/sim-time-sec ge 0.0 </condition>
      <set name="sas/engaged" value="1"/>
    </event>
    <event name="Touchdown">
      <condition> position/h-agl-ft le 0.0 </condition>
      <set name="simulation/terminate" value="1"/>
      <notify>
        <property caption="time_s"> simulation/sim-time-sec </property>
        <property caption="north_m"> position/distance-from-start-lat-mt </property>
        <property caption="east_m"> position/distance-from-start-lon-mt </property>
      </notify>
    </event>
  </run>
  <output name="vtail_glider_lc2.csv" type="CSV" rate="10">
    <property caption="h_ft"> position/h-sl-ft </property>
    <property caption="mach"> velocities/mach </property>
    <property caption="alpha_deg"> aero/alpha-deg </property>
    <property caption="beta_deg"> aero/beta-deg </property>
    <property caption="phi_deg"> attitude/phi-deg </property>
    <property caption="theta_deg"> attitude/theta-deg </property>
    <property caption="psi_deg"> attitude/psi-deg </property>
    <property caption="north_m"> position/distance-from-start-lat-mt </property>
    <property caption="east_m"> position/distance-from-start-lon-mt </property>
    <property caption="rcf_rad"> fcs/rcf-pos-rad </property>
    <property caption="lcf_rad"> fcs/lcf-pos-rad </property>
  </output>
</runscript>
