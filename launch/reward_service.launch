<launch>
  <!-- A learned, label-free reward for any transition: service annotate_transitions
       (synil/AnnotateTransitions) with a model from synil_train_reward. -->
  <arg name="reward_model"/>
  <node pkg="synil" type="reward_service" name="reward_service" output="screen">
    <param name="reward_model" value="$(arg reward_model)"/>
  </node>
</launch>
