<!-- One whole demonstration by a scripted operator, scored live against a reference (no rviz, no
     recorder): what scripts/live_grades.sh measures for docs/live_feedback.md. -->
<launch>
  <arg name="operator"/>
  <arg name="stats"/>
  <arg name="reference"/>
  <arg name="first_seed" default="100000"/>
  <include file="$(find synil)/launch/sim.launch"><arg name="mode" value="realtime"/></include>
  <node pkg="synil" type="scoring" name="scoring" output="log">
    <param name="stats" value="$(arg stats)"/>
    <param name="reference" value="$(arg reference)"/>
    <param name="horizon" value="20"/>
    <param name="stride" value="1"/>
  </node>
  <node pkg="synil" type="demonstrator" name="demonstrator" output="screen" required="true">
    <param name="operator" value="$(arg operator)"/>
    <param name="episodes" value="1"/>
    <param name="first_seed" value="$(arg first_seed)"/>
    <param name="use_recorder" value="false"/>
  </node>
</launch>
