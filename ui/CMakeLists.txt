# ui: the teaching interface. Two libraries, dependencies pointing one way:
#   vvrt_ui_model  the GL-free, ImGui-free models (ray calculation, TF editor, tutorial),
#                  tested on the CPU alone;
#   vvrt_ui        the Dear ImGui panels that draw and edit them, on the desktop and in VR.
