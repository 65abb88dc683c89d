<!-- A small Mitsuba 3 scene for Kousen's importer: a rough gold ball, a rough plastic ball and a
     glass ball on a square floor, lit by a spherical area light and a dim constant sky.
     Written for Kousen's tests and README (CC0). Render: ./build/kousen render scenes/mitsuba/spheres.xml -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="9"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 1.2, 5" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="480"/>
            <integer name="height" value="270"/>
            <rfilter type="gaussian"/>
        </film>
    </sensor>

    <emitter type="constant">
        <rgb name="radiance" value="0.08, 0.09, 0.12"/>
    </emitter>

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="4"/>
        </transform>
        <ref id="floor"/>
    </shape>
    <bsdf type="diffuse" id="floor">
        <texture type="checkerboard" name="reflectance">
            <rgb name="color0" value="0.7"/>
            <rgb name="color1" value="0.2"/>
            <transform name="to_uv">
                <scale x="8" y="8"/>
            </transform>
        </texture>
    </bsdf>

    <shape type="sphere">
        <point name="center" x="-2" y="4" z="3"/>
        <float name="radius" value="0.5"/>
        <emitter type="area">
            <rgb name="radiance" value="18, 16, 14"/>
        </emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.2" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.15"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.5" z="0.4"/>
        <float name="radius" value="0.5"/>
        <bsdf type="dielectric">
            <string name="int_ior" value="bk7"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.2" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughplastic">
            <rgb name="diffuse_reflectance" value="0.1, 0.15, 0.6"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </shape>
</scene>
