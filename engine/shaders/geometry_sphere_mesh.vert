// geometry_sphere_mesh.vert — spheres as UV meshes (after geometry_common.vert).
//
// The unit sphere mesh scaled and moved (the fallback when impostors are switched off).
layout(location = 2) in vec4 iCentreRadius;
layout(location = 4) in vec4 iColour;
void main() {
  emit(iCentreRadius.xyz + aPosition * iCentreRadius.w, aNormal, iColour);
}
