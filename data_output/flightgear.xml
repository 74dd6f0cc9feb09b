<?xml version="1.0"?>
<!-- JSBSim's FlightGear output: the native-fdm packet, UDP to localhost:5550 at 60 Hz.
     Watch a stock-script glide:  fgfs --fdm=null --native-fdm=socket,in,60,,5550,udp
     then  glider-jsbsim vtail_glider_lc2 --flightgear  (or jsbsim ... logdirectivefile=data_output/flightgear.xml). -->
<output name="localhost" type="FLIGHTGEAR" port="5550" protocol="UDP" rate="60"/>
