<launch>
  <!-- The live demo for a person: the simulated arm in realtime mode (20 Hz), driven by one
       scripted operator or by you from the keyboard, the recorder (one bag per episode in
       `dir`), the scoring node and rviz, so the synergy score moves while a demonstration runs
       (the end-effector trail is coloured red for low, green for high scores).

         roslaunch synil demo.launch                              better_operator_1
         roslaunch synil demo.launch operator:=worse_operator_2   any of config/operators.yaml
         roslaunch synil demo.launch operator:=keyboard           you drive (keys in a terminal)

       operator:=keyboard opens scripts/keyboard_teleop.py in a terminal window (`terminal`,
       default x-terminal-emulator -e); with teleop_window:=false run
       `rosrun synil keyboard_teleop.py` in a second shell yourself. Its keys b / k / x start,
       keep and discard a recorded episode.
       stats: online (running statistics, WARN on /diagnostics) or a stats.yaml of a pipeline
       run (results/quick/stats.yaml) so the scores match the offline ones.
       reference: that run's scores (results/quick/scores.csv) to see each window as a percentile
       and grade among them (needs the same H and eta, and stats of the same dimensions). -->
  <arg name="operator" default="better_operator_1"/>
  <arg name="episodes" default="20"/>
  <arg name="dir" default="$(env HOME)/synil_demos"/>
  <arg name="record" default="true"/>
  <arg name="stats" default="online"/>
  <arg name="reference" default=""/>
  <arg name="first_seed" default="0"/>
  <arg name="rviz" default="true"/>
  <arg name="terminal" default="x-terminal-emulator -e"/>
  <arg name="teleop_window" default="true"/>

  <include if="$(arg record)" file="$(find synil)/launch/record.launch">
    <arg name="dir" value="$(arg dir)"/>
  </include>
  <include file="$(find synil)/launch/score_live.launch">
    <arg name="operator" value="$(eval 'none' if operator == 'keyboard' else operator)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="stats" value="$(arg stats)"/>
    <arg name="reference" value="$(arg reference)"/>
    <arg name="first_seed" value="$(arg first_seed)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
  <node if="$(eval operator == 'keyboard' and teleop_window)" pkg="synil" type="keyboard_teleop.py" name="keyboard_teleop"
        output="screen" launch-prefix="$(arg terminal)"/>
</launch>
