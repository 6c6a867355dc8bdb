/* From --model NAME|PATH to a ModelSpec. Names are the models tools/setup.sh
 * installs into the models cache ($CPOBU_HOME/models, default
 * ~/.cache/cpobu/models): yolov3-tiny (the default) and yolov8-fall (the
 * converted YOLOv8s person model); a path picks the family by its extension (.cfg or
 * .weights: Darknet YOLO with the sibling file; .onnx: YOLOv8 layout; .pb:
 * TensorFlow SSD with the sibling .pbtxt). Nothing is downloaded. */
#ifndef CP_DETECT_MODEL_RESOLVE_H
#define CP_DETECT_MODEL_RESOLVE_H

#include <string>

#include "model.h"

namespace cpd {

/* The models cache: models_dir if not empty, else $CPOBU_HOME/models, else
 * $HOME/.cache/cpobu/models. */
std::string models_dir(const char *models_dir_cfg);

/* Resolves name_or_path. input (0 = the model's default) and person_classes
 * ("" = the model's default) override. Returns 0, or CP_ERR_ARG /
 * CP_ERR_IO with a one-line reason (unknown name, missing file). */
int resolve_model(const char *name_or_path, const char *models_dir_cfg, int input,
                  const char *person_classes, ModelSpec &out, std::string &err);

} // namespace cpd

#endif
