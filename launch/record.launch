<launch>
  <!-- The demonstration recorder: one bag per episode under `dir`, started and stopped by the
       services recorder/start_episode and recorder/stop_episode (the demonstrator calls them;
       for teleoperation call them yourself, e.g. rosservice call /recorder/start_episode).
       topics_config: record a real robot's state and action topics paired at a fixed rate
       (config/topics.yaml) instead of arm/state_action. compression: none or lz4. -->
  <arg name="dir" default="$(env HOME)/synil_demos"/>
  <arg name="compression" default="none"/>
  <arg name="topics_config" default=""/>
  <arg name="min_free_gib" default="1.0"/>
  <node pkg="synil" type="recorder" name="recorder" output="screen">
    <param name="directory" value="$(arg dir)"/>
    <param name="compression" value="$(arg compression)"/>
    <param name="topics_config" value="$(arg topics_config)"/>
    <param name="min_free_bytes" value="$(eval float(arg('min_free_gib')) * 1073741824.0)"/>
  </node>
</launch>
