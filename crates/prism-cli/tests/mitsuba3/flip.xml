<scene version="3.0.0">
  <!-- flip_normals on each shape (one-sided diffuse seen from its back is black), a flipped open cylinder lit inside, a flipped emitter, a flipped glass sphere (a bubble), spheres under mirroring to_world transforms (Mitsuba turns them inside out) and a flipped emitting sphere. -->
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
  <shape type="rectangle"><transform name="to_world"><scale value="8"/><rotate x="1" angle="-90"/><translate y="-1.3"/></transform><bsdf type="diffuse"><texture type="checkerboard" name="reflectance"><rgb name="color0" value="0.7, 0.6, 0.5"/><rgb name="color1" value="0.2, 0.25, 0.3"/><transform name="to_uv"><scale value="8"/></transform></texture></bsdf></shape>
  <shape type="ply"><string name="filename" value="quad.ply"/><boolean name="flip_normals" value="true"/><transform name="to_world"><rotate y="1" angle="30"/><scale value="0.45"/><translate x="-3.2" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf></shape>
  <shape type="obj"><string name="filename" value="quad.obj"/><boolean name="flip_normals" value="true"/><transform name="to_world"><rotate y="1" angle="150"/><scale value="0.45"/><translate x="-2.1" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf></shape>
  <shape type="serialized"><string name="filename" value="quad.serialized"/><boolean name="flip_normals" value="true"/><transform name="to_world"><rotate x="1" angle="20"/><scale value="0.45"/><translate x="-1" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf></shape>
  <shape type="rectangle"><boolean name="flip_normals" value="true"/><transform name="to_world"><rotate y="1" angle="200"/><scale value="0.45"/><translate x="0.1" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.6, 0.8"/></bsdf></shape>
  <shape type="disk"><boolean name="flip_normals" value="true"/><transform name="to_world"><rotate x="1" angle="160"/><scale value="0.45"/><translate x="1.2" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.6, 0.8"/></bsdf></shape>
  <shape type="sphere"><boolean name="flip_normals" value="true"/><transform name="to_world"><scale value="0.45"/><translate x="2.3" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf></shape>
  <shape type="cube"><boolean name="flip_normals" value="true"/><transform name="to_world"><rotate y="1" angle="35"/><rotate x="1" angle="25"/><scale value="0.35"/><translate x="3.3" y="0.55" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf></shape>
  <shape type="cylinder"><boolean name="flip_normals" value="true"/><float name="radius" value="0.4"/><point name="p0" x="-3" y="-0.85" z="-0.4"/><point name="p1" x="-2.7" y="-0.35" z="0.5"/><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf></shape>
  <shape type="rectangle"><boolean name="flip_normals" value="true"/><transform name="to_world"><scale value="0.4"/><translate x="-1.6" y="-0.65" z="0"/></transform><emitter type="area"><rgb name="radiance" value="2, 1, 0.5"/></emitter></shape>
  <shape type="sphere"><boolean name="flip_normals" value="true"/><transform name="to_world"><scale value="0.5"/><translate x="-0.4" y="-0.65" z="0"/></transform><bsdf type="dielectric"/></shape>
  <shape type="sphere"><transform name="to_world"><scale x="-1"/><scale value="0.45"/><translate x="0.9" y="-0.65" z="0"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf></shape>
  <shape type="sphere"><transform name="to_world"><scale z="-1"/><scale value="0.45"/><translate x="2.1" y="-0.65" z="0"/></transform><boolean name="flip_normals" value="true"/><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf></shape>
  <shape type="sphere"><boolean name="flip_normals" value="true"/><transform name="to_world"><scale value="0.4"/><translate x="3.2" y="-0.65" z="0"/></transform><emitter type="area"><rgb name="radiance" value="1, 2, 4"/></emitter></shape>
</scene>
