<?xml version="1.0"?>
<!-- JSBSim's FlightGear output: the native-fdm packet, UDP to localhost:5550 at 60 Hz.
     In FlightGear: fgfs with fdm=null and native-fdm=socket,in,60,,5550,udp (README, "Watching a flight").
     (XML comments cannot hold a double hyphen, so the options are written without theirs.) -->
<output name="localhost" type="FLIGHTGEAR" port="5550" protocol="UDP" rate="60"/>
