<launch>
  <!-- A trained actor on the simulated arm: bridge + policy node (+ the scoring node, so the
       policy's own synergy is visible on synergy_score). mode: lockstep or realtime. -->
  <arg name="policy"/>
  <arg name="mode" default="realtime"/>
  <arg name="horizon" default="500"/>
  <arg name="stats" default="online"/>
  <include file="$(find synil)/launch/sim.launch">
    <arg name="mode" value="$(arg mode)"/>
  </include>
  <node pkg="synil" type="policy" name="policy" output="screen">
    <param name="policy" value="$(arg policy)"/>
    <param name="horizon" value="$(arg horizon)"/>
  </node>
  <node pkg="synil" type="scoring" name="scoring">
    <param name="stats" value="$(arg stats)"/>
    <param name="stride" value="1"/>
  </node>
</launch>
