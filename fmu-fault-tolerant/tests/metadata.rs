//! The variable table is the single source of truth: well-formed, GUID
//! current, committed modelDescription.xml generated from it.

#[test]
fn metadata_is_generated_from_the_variable_table() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription");
    fmi2_cs::xml::check_metadata::<QuadFaultTolerant::QuadFaultTolerant>(&dir, env!("CARGO_PKG_VERSION")).unwrap();
}
