# The vision stages on the synthetic camera, in two processes as DESIGN.md places them: the
# camera on the robot, detector and segmenter on the laptop. The camera draws one figure
# eight and ends the run (exit 0); the segmenter publishes it as a Gesture on gesture/stroke.
#
#   airpath run share/airpath_vision/deploy/vision_synthetic.yaml
#   airpath run .../vision_synthetic.yaml --set camera.figure=s_curve --set camera.ball_bgr=[30,30,220]
#   airpath topic echo gesture/stroke
domain_id: 43
processes:
  robot:
    components:
      camera:
        type: airpath_vision::Camera
        params: {source: synthetic, figure: figure_eight, path_duration_s: 4.0, pause_s: 1.0,
                 exit_at_end: true}
  laptop:
    threads: 2
    components:
      blob_detector:
        type: airpath_vision::BlobDetector
        params: {hsv_lo: [45, 100, 70], hsv_hi: [75, 255, 255], min_area_px: 50}
      gesture_segmenter:
        type: airpath_vision::GestureSegmenter
        params: {start_frames: 3, end_timeout_s: 0.5, min_points: 10}
