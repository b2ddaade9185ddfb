//! `docs/variables.md` holds each FMU's generated variable table between markers; a table that
//! no longer matches its declaration is stale documentation.

use fmu_build::readme::readme_with_variable_table;
use uav_track_fmu::fmi2::model_description::variable_table_markdown;
use uav_track_fmu::fmu::Model;
use uav_track_fmu::models::{
    TrackingControllerFmu, TrajectoryGeneratorFmu, UavPlant6DofFmu, UavPlantFmu,
};

fn assert_table_is_current<M: Model>() {
    let path = format!("{}/../docs/variables.md", env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(&path).unwrap();
    let marker = format!("<!-- variables:{} -->", M::MODEL_IDENTIFIER);
    assert!(doc.contains(&marker), "docs/variables.md lacks {marker}");
    assert!(
        readme_with_variable_table(&doc, M::MODEL_IDENTIFIER, &variable_table_markdown::<M>())
            == doc,
        "the {} table in docs/variables.md is stale: run `cargo run -p fmu-build -- \
         --update-model-descriptions`",
        M::MODEL_IDENTIFIER
    );
}

#[test]
fn every_variable_table_in_the_docs_is_current() {
    assert_table_is_current::<UavPlantFmu>();
    assert_table_is_current::<UavPlant6DofFmu>();
    assert_table_is_current::<TrackingControllerFmu>();
    assert_table_is_current::<TrajectoryGeneratorFmu>();
}
