<launch>
  <!-- The live graph of `make soak` (scripts/soak/soak.py drives it; no person involved): the
       bridge in realtime mode at `rate` Hz, the recorder, the scoring node twice (a separate
       process in /remote, a nodelet in /nodelet, both on /arm/state_action) and the reward
       service. The driver commands the arm, cuts the episodes and asks the reward service. -->
  <arg name="dir"/>
  <arg name="reward_model"/>
  <arg name="rate" default="100"/>
  <arg name="min_free_gib" default="0.5"/>
  <node pkg="synil" type="arm_bridge" name="arm_bridge" output="log" required="true">
    <param name="mode" value="realtime"/>
    <param name="rate" value="$(arg rate)"/>
    <!-- the driver's commands come at the bridge's rate; a pause of 1 s holds position -->
    <param name="command_timeout" value="1.0"/>
  </node>
  <node pkg="synil" type="recorder" name="recorder" output="log">
    <param name="directory" value="$(arg dir)"/>
    <param name="min_free_bytes" value="$(eval float(arg('min_free_gib')) * 1073741824.0)"/>
  </node>
  <node pkg="synil" type="scoring" name="scoring" ns="remote" output="log">
    <param name="stats" value="online"/>
    <param name="horizon" value="20"/>
    <param name="stride" value="1"/>
    <remap from="arm/state_action" to="/arm/state_action"/>
  </node>
  <group ns="nodelet">
    <node pkg="nodelet" type="nodelet" name="manager" args="manager" output="log"/>
    <node pkg="nodelet" type="nodelet" name="scoring" args="load synil/ScoringNodelet manager"
          output="log">
      <param name="stats" value="online"/>
      <param name="horizon" value="20"/>
      <param name="stride" value="1"/>
      <remap from="arm/state_action" to="/arm/state_action"/>
    </node>
  </group>
  <node pkg="synil" type="reward_service" name="reward_service" output="log">
    <param name="reward_model" value="$(arg reward_model)"/>
  </node>
</launch>
