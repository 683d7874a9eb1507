//! Facts about nodes every Maya scene has without creating them, and the node types that
//! live in the DAG (used until a node's type is known to the schema).

/// The type of one of Maya's default nodes, by name (`time1` -> `time`). Files address
/// these with `select -ne :name` and in plugs (`:defaultLightSet.message`).
pub fn default_node_type(name: &[u8]) -> Option<&'static str> {
    Some(match name {
        b"time1" => "time",
        b"sequenceManager1" => "sequenceManager",
        b"renderPartition" | b"characterPartition" => "partition",
        b"renderGlobalsList1" => "renderGlobalsList",
        b"defaultRenderGlobals" => "renderGlobals",
        b"defaultResolution" => "resolution",
        b"defaultLightSet" | b"defaultObjectSet" => "objectSet",
        b"initialShadingGroup" | b"initialParticleSE" => "shadingEngine",
        b"initialMaterialInfo" => "materialInfo",
        b"lambert1" => "lambert",
        b"standardSurface1" => "standardSurface",
        b"openPBR_shader1" => "openPBRSurface",
        b"particleCloud1" => "particleCloud",
        b"shaderGlow1" => "shaderGlow",
        b"defaultShaderList1" => "defaultShaderList",
        b"defaultTextureList1" => "defaultTextureList",
        b"defaultRenderUtilityList1" => "defaultRenderUtilityList",
        b"defaultRenderingList1" => "defaultRenderingList",
        b"postProcessList1" => "postProcessList",
        b"lightList1" => "lightList",
        b"defaultLightList1" => "defaultLightList",
        b"hardwareRenderGlobals" | b"defaultHardwareRenderGlobals" => "hwRenderGlobals",
        b"hardwareRenderingGlobals" => "hardwareRenderingGlobals",
        b"defaultColorMgtGlobals" => "colorManagementGlobals",
        b"ikSystem" => "ikSystem",
        b"strokeGlobals" => "strokeGlobals",
        b"globalCacheControl" => "globalCacheControl",
        b"dof1" => "dof",
        b"hyperGraphInfo" => "hyperGraphInfo",
        b"hyperGraphLayout" => "hyperLayout",
        b"defaultViewColorManager" => "viewColorManager",
        b"sharedReferenceNode" => "reference",
        b"initialTextureBakeSet" | b"initialVertexBakeSet" => "textureBakeSet",
        b"defaultMayaUsdPublicShaders" => "objectSet",
        _ => return None,
    })
}

/// Node types that are DAG nodes (transforms and shapes), for nodes whose type the schema
/// does not place. Plug-in shapes not listed here still become DAG nodes as soon as the
/// file parents them.
pub fn is_dag_type(t: &[u8]) -> bool {
    matches!(
        t,
        b"transform"
            | b"joint"
            | b"ikHandle"
            | b"ikEffector"
            | b"hikIKEffector"
            | b"mesh"
            | b"nurbsCurve"
            | b"nurbsSurface"
            | b"subdiv"
            | b"locator"
            | b"camera"
            | b"stereoRigCamera"
            | b"imagePlane"
            | b"lattice"
            | b"baseLattice"
            | b"clusterHandle"
            | b"deformBend"
            | b"deformSquash"
            | b"deformTwist"
            | b"deformWave"
            | b"deformFlare"
            | b"deformSine"
            | b"pointLight"
            | b"spotLight"
            | b"directionalLight"
            | b"areaLight"
            | b"ambientLight"
            | b"volumeLight"
            | b"aiAreaLight"
            | b"aiSkyDomeLight"
            | b"aiMeshLight"
            | b"aiPhotometricLight"
            | b"aiStandIn"
            | b"gpuCache"
            | b"mayaUsdProxyShape"
            | b"pxrUsdReferenceAssembly"
            | b"particle"
            | b"nParticle"
            | b"nucleus"
            | b"pointEmitter"
            | b"instancer"
            | b"follicle"
            | b"hairSystem"
            | b"pfxHair"
            | b"stroke"
            | b"pfxToon"
            | b"motionTrailShape"
            | b"snapshotShape"
            | b"place3dTexture"
            | b"assemblyReference"
            | b"assemblyDefinition"
            | b"dagContainer"
            | b"parentConstraint"
            | b"pointConstraint"
            | b"orientConstraint"
            | b"scaleConstraint"
            | b"aimConstraint"
            | b"poleVectorConstraint"
            | b"geometryConstraint"
            | b"normalConstraint"
            | b"tangentConstraint"
            | b"pointOnPolyConstraint"
            | b"lightLinkerShape"
            | b"distanceDimShape"
            | b"annotationShape"
            | b"fluidShape"
            | b"nCloth"
            | b"nRigid"
            | b"dynamicConstraint"
            | b"fieldManip"
            | b"airField"
            | b"gravityField"
            | b"turbulenceField"
            | b"radialField"
            | b"dragField"
            | b"newtonField"
            | b"uniformField"
            | b"vortexField"
            | b"volumeAxisField"
            | b"renderBox"
            | b"renderSphere"
            | b"renderCone"
            | b"implicitBox"
            | b"implicitSphere"
            | b"implicitCone"
            | b"RenderManArchive"
            | b"PxrDomeLight"
            | b"PxrRectLight"
            | b"PxrSphereLight"
            | b"PxrDiskLight"
            | b"PxrDistantLight"
    )
}
