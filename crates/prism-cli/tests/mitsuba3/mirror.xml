<scene version="3.0.0">
  <!-- Mirroring to_world transforms: a mesh without vertex normals (or with face_normals) faces by its winding in world space, one with normals by them; a sphere turns inside out, a cube, rectangle and cylinder do not. One-sided diffuse under a constant light and an area light. -->
  <default name="spp" value="64"/>
  <integrator type="path"><integer name="max_depth" value="6"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="50"/>
    <transform name="to_world"><lookat origin="0, 1.2, 7" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="96"/><integer name="height" value="48"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="0.5"/></emitter>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="90"/><scale value="2"/><translate x="0" y="4" z="1"/></transform><emitter type="area"><rgb name="radiance" value="3"/></emitter></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="8"/><rotate x="1" angle="-90"/><translate y="-1.3"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.4, 0.45, 0.5"/></bsdf></shape>
  <shape type="ply"><string name="filename" value="quad.ply"/><transform name="to_world"><scale z="-1"/><rotate y="1" angle="25"/><scale value="0.45"/><translate x="-3" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf></shape>
  <shape type="ply"><string name="filename" value="quad_normals.ply"/><transform name="to_world"><scale z="-1"/><rotate y="1" angle="25"/><scale value="0.45"/><translate x="-1.8" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf></shape>
  <shape type="ply"><string name="filename" value="quad_normals.ply"/><boolean name="face_normals" value="true"/><transform name="to_world"><scale z="-1"/><rotate y="1" angle="25"/><scale value="0.45"/><translate x="-0.6" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.4, 0.6"/></bsdf></shape>
  <shape type="obj"><string name="filename" value="quad.obj"/><transform name="to_world"><scale z="-1"/><rotate y="1" angle="-25"/><scale value="0.45"/><translate x="0.6" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.6, 0.8"/></bsdf></shape>
  <shape type="serialized"><string name="filename" value="quad.serialized"/><boolean name="flip_normals" value="true"/><transform name="to_world"><scale z="-1"/><rotate y="1" angle="-25"/><scale value="0.45"/><translate x="1.8" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.7, 0.3"/></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><scale x="-1"/><rotate y="1" angle="180"/><scale value="0.45"/><translate x="3" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.6, 0.8"/></bsdf></shape>
  <shape type="sphere"><transform name="to_world"><scale x="-1" y="-1"/><scale value="0.45"/><translate x="-3" y="-0.65" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf></shape>
  <shape type="sphere"><transform name="to_world"><scale x="-1" y="-1" z="-1"/><scale value="0.45"/><translate x="-1.8" y="-0.65" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf></shape>
  <shape type="cube"><transform name="to_world"><scale y="-1"/><rotate y="1" angle="35"/><rotate x="1" angle="25"/><scale value="0.35"/><translate x="-0.6" y="-0.65" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf></shape>
  <shape type="cylinder"><float name="radius" value="0.4"/><point name="p0" x="1.2" y="-0.85" z="-0.4"/><point name="p1" x="0.7" y="-0.35" z="0.5"/><transform name="to_world"><scale x="-1"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf></shape>
  <shape type="sphere"><transform name="to_world"><scale y="-1"/><scale value="0.3"/><translate x="2" y="-0.2" z="0"/></transform><emitter type="area"><rgb name="radiance" value="1, 2, 4"/></emitter></shape>
  <shape type="sphere"><boolean name="flip_normals" value="true"/><transform name="to_world"><scale y="-1"/><scale value="0.3"/><translate x="3.1" y="-0.2" z="0"/></transform><emitter type="area"><rgb name="radiance" value="4, 2, 1"/></emitter></shape>
</scene>
