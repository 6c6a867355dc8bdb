# The detector: OpenCV DNN detection, late fusion, cp-detect and cp-eval.
