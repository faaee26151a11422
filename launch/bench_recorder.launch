<launch>
  <!-- Benchmark (not CI): the recorder at 1 kHz x 30-dim StateAction for 10 minutes, then the
       overload search (5 s each at rising rates). Prints sent / in bag / dropped / CPU per run.
       Usage: roslaunch synil bench_recorder.launch [seconds:=600] [dir:=/tmp/synil_bench] -->
  <arg name="dir" default="/tmp/synil_bench_recorder"/>
  <arg name="seconds" default="600"/>
  <arg name="rates" default="[1000.0]"/>
  <node pkg="synil" type="recorder" name="recorder" output="screen">
    <param name="directory" value="$(arg dir)"/>
    <param name="final_state_topic" value=""/>
  </node>
  <node pkg="synil" type="synil_bench_recorder" name="bench" output="screen" required="true">
    <rosparam param="rates" subst_value="true">$(arg rates)</rosparam>
    <param name="seconds" value="$(arg seconds)"/>
  </node>
</launch>
