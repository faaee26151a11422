<launch>
  <!-- Benchmark (not CI): reward_service and its benchmark client (synil_bench_reward_service)
       for 10 000 transitions: in-process prediction, message cost and both round trips. -->
  <arg name="reward_model"/>
  <arg name="transitions" default="10000"/>
  <arg name="threads" default="1"/>
  <node pkg="synil" type="reward_service" name="reward_service" output="screen">
    <param name="reward_model" value="$(arg reward_model)"/>
    <param name="threads" value="$(arg threads)"/>
  </node>
  <node pkg="synil" type="synil_bench_reward_service" name="bench" output="screen" required="true">
    <param name="reward_model" value="$(arg reward_model)"/>
    <param name="transitions" value="$(arg transitions)"/>
    <param name="threads" value="$(arg threads)"/>
  </node>
</launch>
