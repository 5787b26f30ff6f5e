add_library(bondline_agents
  src/control/control_status.cpp
  src/control/position_controller.cpp
  src/control/thrust_attitude_mapping.cpp
  src/control/attitude_controller.cpp
  src/control/rate_controller.cpp
  src/control/control_allocator.cpp
  src/control/joint_servo_controller.cpp
  src/control/arm_load_model.cpp
  src/control/flight_control_stack.cpp
  src/control/tustin_biquad.cpp
  src/control/force_measurement_chain.cpp
  src/control/impedance_filter.cpp
  src/control/stiffness_adaptation.cpp
  src/control/beta_split.cpp
  src/flight/straight_segment.cpp
  src/contact/blob_overlap.cpp
  src/contact/contact_controller.cpp
  src/contact/force_controlled_motion.cpp
  src/contact/reachable_force.cpp
  src/contact/surface_stiffness_estimator.cpp
  src/planning/model_in_the_loop.cpp
  src/compute_worker.cpp
  src/skills/flight_skills.cpp
  src/skills/contact_skills.cpp
  src/skills/approach_skill.cpp
  src/skills/skill_executor.cpp
  src/skills/skill_agent.cpp
  src/skills/goal_sequence.cpp
  src/skills/spray_skill.cpp
  src/skills/survey_skill.cpp
  src/skills/skill_parameters.cpp
  src/control/controller_parameters.cpp)
target_include_directories(bondline_agents PUBLIC include)
find_package(Threads REQUIRED)
target_link_libraries(bondline_agents PUBLIC bondline_core bondline_planning bondline_perception Threads::Threads
                      PRIVATE yaml-cpp bondline_warnings)

# Planning (issue 4): time parametrisation of waypoint paths. Its own target:
# it depends on nothing but core, and the planner tools need nothing else.
add_library(bondline_planning
  src/planning/cubic_spline_path.cpp
  src/planning/stage_lp.cpp
  src/planning/in_stage_limits.cpp
  src/planning/toppra.cpp
  src/planning/step_interpolation.cpp
  src/planning/trajectory_sampler.cpp
  src/planning/dof_roles.cpp)
target_include_directories(bondline_planning PUBLIC include)
target_link_libraries(bondline_planning PUBLIC bondline_core PRIVATE bondline_warnings)

# Perception (issue 5): the blob detection framework of the paper's Figure 6.
# OpenCV and PCL stay private: no public header includes them.
add_library(bondline_perception
  src/perception/blob_detector.cpp
  src/perception/blob_3d.cpp
  src/perception/pose_tracker.cpp
  src/perception/world_transform.cpp
  src/perception/blob_kalman_filter.cpp
  src/perception/blob_world_estimator.cpp
  src/perception/blob_pipeline.cpp
  src/perception/blob_perception.cpp
  src/perception/off_tick_perception.cpp
  src/perception/perception_parameters.cpp)
target_include_directories(bondline_perception PUBLIC include)
target_link_libraries(bondline_perception
  PUBLIC bondline_core
  PRIVATE opencv_core opencv_imgproc opencv_features2d pcl_common pcl_sample_consensus pcl_segmentation
          yaml-cpp bondline_warnings)
