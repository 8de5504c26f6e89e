# xr: the headset mode through OpenXR (Debian's loader). Every xr* call of the project lives
# here; the GL it needs comes from engine/.
