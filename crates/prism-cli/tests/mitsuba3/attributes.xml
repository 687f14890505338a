<scene version="3.0.0">
  <!-- Mesh attributes (mesh_attribute): float vertex colours; uchar vertex colours, which Mitsuba 3.9.1 keeps as 0..255 (scaled by 1/255 here); uchar face colours; a ushort value Mitsuba scales to [0, 1] and decodes from sRGB (grey). -->
  <default name="spp" value="64"/>
  <integrator type="path"><integer name="max_depth" value="4"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, 6" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="0.6"/></emitter>
  <shape type="ply"><string name="filename" value="float_colors.ply"/><transform name="to_world"><scale value="0.8"/><translate x="-0.9" y="0.9" z="0"/></transform><bsdf type="diffuse"><texture type="mesh_attribute" name="reflectance"><string name="name" value="vertex_color"/></texture></bsdf></shape>
  <shape type="ply"><string name="filename" value="uchar_colors.ply"/><transform name="to_world"><scale value="0.8"/><translate x="0.9" y="0.9" z="0"/></transform><bsdf type="diffuse"><texture type="mesh_attribute" name="reflectance"><string name="name" value="vertex_color"/><float name="scale" value="0.00392156862745098"/></texture></bsdf></shape>
  <shape type="ply"><string name="filename" value="face_colors.ply"/><transform name="to_world"><scale value="0.8"/><translate x="-0.9" y="-0.9" z="0"/></transform><bsdf type="diffuse"><texture type="mesh_attribute" name="reflectance"><string name="name" value="face_color"/><float name="scale" value="0.0035"/></texture></bsdf></shape>
  <shape type="ply"><string name="filename" value="face_colors.ply"/><transform name="to_world"><scale value="0.8"/><translate x="0.9" y="-0.9" z="0"/></transform><bsdf type="diffuse"><texture type="mesh_attribute" name="reflectance"><string name="name" value="vertex_q"/></texture></bsdf></shape>
</scene>
