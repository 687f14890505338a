<scene version="3.0.0">
    <default name="spp" value="256"/>
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.3, 5" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="32"/>
            <integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
    </sensor>
    <emitter type="constant">
        <rgb name="radiance" value="0.1"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1.2"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="3.5" z="0"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="6"/>
        </emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="5"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.45"/>
        </bsdf>
    </shape>
    <!-- A diamond-like sheet, tinted, in front of a white sphere. -->
    <shape type="sphere">
        <point name="center" x="-0.75" y="0.45" z="-0.4"/>
        <float name="radius" value="0.45"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.85"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.55" y="0.65"/>
            <rotate y="1" angle="25"/>
            <translate x="-0.75" y="0.65" z="0.5"/>
        </transform>
        <bsdf type="thindielectric">
            <string name="int_ior" value="diamond"/>
            <string name="ext_ior" value="air"/>
            <rgb name="specular_transmittance" value="0.9, 0.75, 0.6"/>
        </bsdf>
    </shape>
    <!-- Red diffuse and rough gold, blended by a checkerboard. -->
    <shape type="sphere">
        <point name="center" x="0.75" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="blendbsdf">
            <texture name="weight" type="checkerboard">
                <rgb name="color0" value="0.2"/>
                <rgb name="color1" value="0.8"/>
                <transform name="to_uv">
                    <scale value="4"/>
                </transform>
            </texture>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.7, 0.2, 0.15"/>
            </bsdf>
            <bsdf type="roughconductor">
                <string name="material" value="Au"/>
                <float name="alpha" value="0.2"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>
