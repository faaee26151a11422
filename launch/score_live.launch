<launch>
  <!-- Live synergy feedback: the arm bridge in realtime mode driven by a scripted operator (or by
       you: operator:=none and publish synil/ArmCommand on arm/command, e.g. with
       scripts/keyboard_teleop.py), the scoring node, robot_state_publisher and rviz showing the
       arm, the end-effector trail coloured by score (red low, green high) and the score value.
       stats: a file written by synil_score (stats-out option), or online (running statistics).
       reference: a synil_score output CSV of trusted demonstrations (e.g. results/quick/scores.csv,
       its .meta.yaml beside it, same H and eta): each window is then shown as its percentile
       among the reference's windows and a grade (low / middle / high); empty: xi alone.
       `rosrun synil live_monitor` shows the same in a terminal. -->
  <arg name="operator" default="better_operator_1"/>
  <arg name="episodes" default="1000"/>
  <arg name="stats" default="online"/>
  <arg name="horizon" default="20"/>
  <arg name="stride" default="1"/>
  <arg name="rviz" default="true"/>
  <arg name="reference" default=""/>
  <arg name="first_seed" default="0"/>
  <include file="$(find synil)/launch/sim.launch">
    <arg name="mode" value="realtime"/>
  </include>
  <param name="robot_description"
         command="$(find synil)/scripts/mjcf_to_urdf.py $(find synil)/config/mujoco/arm_can.xml"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <node pkg="synil" type="scoring" name="scoring" output="screen">
    <param name="stats" value="$(arg stats)"/>
    <param name="horizon" value="$(arg horizon)"/>
    <param name="stride" value="$(arg stride)"/>
    <param if="$(eval reference != '')" name="reference" value="$(arg reference)"/>
  </node>
  <node if="$(eval operator != 'none')" pkg="synil" type="demonstrator" name="demonstrator"
        output="screen">
    <param name="operator" value="$(arg operator)"/>
    <param name="episodes" value="$(arg episodes)"/>
    <param name="first_seed" value="$(arg first_seed)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find synil)/rviz/synil.rviz"/>
</launch>
