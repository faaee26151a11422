<launch>
  <!-- Benchmark (not CI): input-to-score latency of the scoring node at 100 Hz x 30 dims,
       stride 1. Prints p50 / p99 / max when it ends. -->
  <arg name="rate" default="100"/>
  <arg name="seconds" default="20"/>
  <node pkg="synil" type="scoring" name="scoring">
    <param name="stats" value="online"/>
    <param name="horizon" value="20"/>
    <param name="stride" value="1"/>
  </node>
  <node pkg="synil" type="synil_bench_scoring_latency" name="bench" output="screen" required="true">
    <param name="rate" value="$(arg rate)"/>
    <param name="seconds" value="$(arg seconds)"/>
  </node>
</launch>
